// cloud2cad models [DIR]: the built-in library of test parts (synth/model_library.h), listed, or
// written into DIR as NAME.step.
#include <iostream>

#include "c2c/synth/model_library.h"
#include "commands.h"

namespace c2c::cli {

void add_models_command(CLI::App& app, const Globals& g) {
  auto* models = app.add_subcommand("models", "Write the built-in test-part library as STEP files");
  auto dir = std::make_shared<std::filesystem::path>();
  auto list = std::make_shared<bool>(false);
  auto force = std::make_shared<bool>(false);
  models->add_option("dir", *dir, "Folder to write NAME.step into");
  models->add_flag("--list", *list, "List the parts instead");
  models->add_flag("-f,--force", *force, "Overwrite existing files");
  models->callback([&g, dir, list, force] {
    if (*list || dir->empty()) {
      for (const auto& m : synth::model_library())
        std::cout << m.name << "  " << m.description << '\n';
      return;
    }
    std::filesystem::create_directories(*dir);
    std::vector<std::filesystem::path> outs;
    for (const auto& m : synth::model_library()) outs.push_back(*dir / (m.name + ".step"));
    check_outputs(outs, {}, *force);
    const auto written = synth::write_model_library(*dir);
    info(g, "wrote " + std::to_string(written.size()) + " models into " + dir->string());
  });
}

}  // namespace c2c::cli
