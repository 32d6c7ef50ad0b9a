namespace evo::transport {}
