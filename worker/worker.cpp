namespace evo::worker {}
