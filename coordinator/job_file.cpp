namespace evo::coordinator {}
