// A shared library without evo's entry points: the loader must say it is not an evo plugin.
extern "C" __attribute__((visibility("default"))) int not_an_evo_plugin() { return 42; }
