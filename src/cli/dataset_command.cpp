// ooze dataset: training data for learned simulators (docs/DATASETS.md). The
// spec is checked here, as strictly as `ooze check` checks a scene; the
// generation itself is the Python module's (ooze.dataset: h5py, NumPy, Dask),
// which this command runs in Debian's python3.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "ooze/dataset_spec.hpp"

namespace ooze::cli {

namespace {

struct DatasetOptions {
  std::string spec, out, scheduler, verify_dir;
  int threads = 1;
  bool quiet = false;
  CLI::App* verify = nullptr;
};

#ifdef OOZE_PYTHON_EXECUTABLE
// Where the package ooze is: the build tree's, else the installed one.
std::string python_package_parent() {
  namespace fs = std::filesystem;
  if (fs::exists(fs::path(OOZE_PYTHON_BUILD_DIR) / "ooze" / "__init__.py"))
    return OOZE_PYTHON_BUILD_DIR;
  return OOZE_PYTHON_INSTALL_DIR;
}
#endif

// Replaces this process with `python3 -m ooze.dataset ARGS`; returns only on failure.
int exec_python(const std::vector<std::string>& args) {
#ifdef OOZE_PYTHON_EXECUTABLE
  const std::string parent = python_package_parent();
  const char* old = std::getenv("PYTHONPATH");
  const std::string path = old && *old ? parent + ":" + old : parent;
  setenv("PYTHONPATH", path.c_str(), 1);
  // -P: the working directory is not put first on sys.path, where a file of
  // the user's could stand in for a package.
  std::vector<std::string> all = {OOZE_PYTHON_EXECUTABLE, "-P", "-m", "ooze.dataset"};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all)
    argv.push_back(a.data());
  argv.push_back(nullptr);
  execv(argv[0], argv.data());
  std::cerr << "ooze dataset: cannot run " << OOZE_PYTHON_EXECUTABLE << ": " << std::strerror(errno)
            << "\n";
  return kExitRunFailed;
#else
  (void)args;
  std::cerr << "ooze dataset: this ooze was built without its Python module (Debian "
               "pybind11-dev and python3-dev), which generates datasets\n";
  return kExitRunFailed;
#endif
}

int dataset(const DatasetOptions& o) {
  if (o.verify->parsed()) return exec_python({"verify", o.verify_dir});
  if (o.spec.empty() || o.out.empty()) {
    std::cerr << "ooze dataset: give a SPEC and --out DIR (or: ooze dataset verify DIR)\n";
    return kExitBadInput;
  }
  if (o.threads < 0 || o.threads > 1024) {
    std::cerr << "ooze dataset: --threads must be 0 (all cores) to 1024, got " << o.threads << "\n";
    return kExitBadInput;
  }
  try {
    load_dataset_spec(o.spec);
  } catch (const SceneLoadError& e) {
    for (const SceneIssue& issue : e.issues())
      std::cerr << issue.format() << "\n";
    return kExitBadInput;
  }
  std::error_code ec;
  std::filesystem::create_directories(o.out, ec);
  if (ec || access(o.out.c_str(), W_OK) != 0) {
    std::cerr << "ooze dataset: --out " << o.out << ": "
              << (ec ? ec.message() : std::string("not writable")) << "\n";
    return kExitBadInput;
  }
  std::vector<std::string> args = {o.spec, "--out", o.out, "--threads", std::to_string(o.threads)};
  if (!o.scheduler.empty()) args.insert(args.end(), {"--scheduler", o.scheduler});
  if (o.quiet) args.push_back("--quiet");
  return exec_python(args);
}

}  // namespace

Runner add_dataset_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "dataset", "Generate training data for learned simulators from a dataset spec");
  auto o = std::make_shared<DatasetOptions>();
  cmd->add_option("spec", o->spec, "Dataset spec (docs/DATASETS.md)");
  cmd->add_option("--out", o->out, "Directory to write the dataset into");
  cmd->add_option("--scheduler", o->scheduler, "A Dask scheduler's address, tcp://HOST:8786");
  cmd->add_option("--threads", o->threads, "Solver threads per trajectory (default 1)");
  cmd->add_flag("--quiet", o->quiet, "No progress and no summary");
  o->verify = cmd->add_subcommand("verify", "Check a dataset's files against its checksums.json");
  o->verify->add_option("dir", o->verify_dir, "The dataset's directory")->required();
  return [o] { return dataset(*o); };
}

}  // namespace ooze::cli
