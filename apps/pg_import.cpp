// pg-import: the explicit path for a dataset file that Playground did not seal (written by h5py or
// another program, or edited and not re-sealed). It is parsed and validated in a child process,
// where a crash or hang inside HDF5 on damaged bytes cannot take this program down, and a sealed
// copy is written atomically; every other app reads only sealed files.
#include <string>

#include <CLI/CLI.hpp>

#include "apps/cli.h"
#include "apps/common.h"
#include "dataset/dataset.h"

namespace pg {
namespace {

int ImportMain(int argc, char** argv) {
  std::string in, out;
  double timeout = 300;
  CLI::App app{"pg-import: check an unsealed HDF5 dataset (robomimic layout as pg-collect writes it) in a\n"
               "separate process and write a sealed copy that the other apps read. Exit 2 if the file is\n"
               "not a valid dataset, or HDF5 crashed or hung reading it; nothing is written then."};
  app.add_option("file", in, "Unsealed dataset (.h5)")->required()->check(CLI::ExistingFile);
  app.add_option("--out", out, "Sealed copy to write")->required();
  app.add_option("--timeout", timeout, "Give up on HDF5 after this many seconds")->capture_default_str()
      ->check(apps::Num(1, 86400));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return apps::ParseExit(app, e, "pg-import");
  }
  dataset::ImportForeign(in, out, timeout);
  std::printf("wrote %s (sealed copy of %s)\n", out.c_str(), in.c_str());
  return 0;
}

}  // namespace
}  // namespace pg

int main(int argc, char** argv) { return pg::apps::Main("pg-import", pg::ImportMain, argc, argv); }
