// `vantage <verb> ...`: registers the verbs, parses, runs the chosen one and turns
// errors into exit codes (see verbs.hpp).

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <iostream>
#include <utility>
#include <vector>

#include "signals.hpp"
#include "vantage/errors.hpp"
#include "verbs.hpp"

#ifndef VANTAGE_VERSION
#define VANTAGE_VERSION "unknown"
#endif

namespace {

// A verb's output lost on the way (a full disk, a closed pipe: `> /dev/full`)
// must not look like success: flush both streams and check them.
int CheckedStdout(int code) {
  errno = 0;
  std::cout.flush();
  const bool flushed = std::fflush(stdout) == 0;
  if (flushed && !std::ferror(stdout) && std::cout.good()) return code;
  const int error = errno;
  std::cerr << "vantage: stdout: cannot write the output"
            << (error != 0 ? std::string(" (") + std::strerror(error) + ")" : "") << "\n";
  return code == vantage::cli::kExitOk || code == vantage::cli::kExitNotMet
             ? vantage::cli::kExitBadInput
             : code;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace vantage::cli;
  // Before any other thread exists (see signals.hpp).
  InstallSignalThread();
  CLI::App app{"vantage: plan depth-camera layouts and run the fused tracker"};
  app.set_version_flag("--version", std::string("vantage ") + VANTAGE_VERSION);
  app.require_subcommand(1);

  // Each verb is one file; add new ones here.
  std::vector<Verb> verbs;
  verbs.push_back(AddValidateVerb(app));
  verbs.push_back(AddCheckVerb(app));
  verbs.push_back(AddExportVerb(app));
  verbs.push_back(AddVerifyVerb(app));
  verbs.push_back(AddPlanVerb(app));
  verbs.push_back(AddSimulateVerb(app));
  verbs.push_back(AddTrackVerb(app));
  verbs.push_back(AddSceneVerb(app));
  verbs.push_back(AddCaptureVerb(app));
  verbs.push_back(AddFuseVerb(app));
  verbs.push_back(AddFollowMeVerb(app));
  verbs.push_back(AddCalibrateVerb(app));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every usage error is bad input.
    return app.exit(e) == 0 ? kExitOk : kExitBadInput;
  }
  for (const Verb& verb : verbs) {
    if (!verb.command->parsed()) continue;
    try {
      return CheckedStdout(verb.run());
    } catch (const vantage::InputError& e) {
      std::cerr << e.what() << "\n";
      return kExitBadInput;
    } catch (const std::exception& e) {
      std::cerr << "vantage: internal error: " << e.what() << "\n";
      return kExitInternal;
    }
  }
  std::cerr << "vantage: internal error: no verb ran\n";
  return kExitInternal;
}
