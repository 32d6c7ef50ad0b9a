// A plugin as one built against another evo would look to the loader: its record names
// evo 0.0.1 and plugin ABI 999. The loader must refuse it before calling evo_plugin_register.
#include <cstdlib>

#include <evo/plugin.hpp>

EVO_PLUGIN_EXPORT const evo::PluginInfo* evo_plugin_info() {
  static const evo::PluginInfo info{999, "0.0.1", GOOGLE_PROTOBUF_VERSION, "other_version"};
  return &info;
}

// Never called: a refused plugin's registration must not run (the test would abort).
EVO_PLUGIN_EXPORT void evo_plugin_register(evo::ProblemRegistry&) { std::abort(); }
