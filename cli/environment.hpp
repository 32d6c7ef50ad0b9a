#pragma once
// The environment variables evo reads, checked once when a command starts: a value that
// cannot be right is an InvalidInput (exit 2) naming the variable and the values it takes,
// before any file is read or any DDS entity created. docs/commands.md lists them.

namespace evo::cli {

/// Checks EVO_LOG_LEVEL, EVO_PLUGIN_PATH, EVO_DATA_DIR and EVO_PYTHON_DIR, and, when
/// `uses_dds`, EVO_DDS_DOMAIN, CYCLONEDDS_URI (its file:// parts exist), EVO_DDS_SECURITY,
/// EVO_DDS_IDENTITY and EVO_DDS_SECURITY_PLUGINS. Unset or empty variables take their
/// defaults and pass. @throws InvalidInput "VARIABLE: 'value' is not ... (valid: ...)".
void check_environment(bool uses_dds);

}  // namespace evo::cli
