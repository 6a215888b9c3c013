// The subcommands of cloud2cad, one file each; each registers itself on the app.
#pragma once

#include <CLI/CLI.hpp>

#include "cli_support.h"

namespace c2c::cli {

void add_info_command(CLI::App& app, const Globals& g);
void add_convert_command(CLI::App& app, const Globals& g);
void add_fit_command(CLI::App& app, const Globals& g);
void add_synth_command(CLI::App& app, const Globals& g);
void add_models_command(CLI::App& app, const Globals& g);
void add_eval_command(CLI::App& app, const Globals& g);
void add_report_command(CLI::App& app, const Globals& g);
void add_index_command(CLI::App& app, const Globals& g);
void add_search_command(CLI::App& app, const Globals& g);

}  // namespace c2c::cli
