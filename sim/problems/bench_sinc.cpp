namespace evo::sim {}
