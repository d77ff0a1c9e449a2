// hexnav credentials DIR...: the services' start-up check of role directories
// (docs/security.md#refusing-to-start), without starting anything.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "hexnav/dds/security.hpp"
#include "support.hpp"

namespace hexnav::cli {

Command add_credentials_command(CLI::App& app) {
  auto dirs = std::make_shared<std::vector<std::string>>();
  CLI::App* sub = app.add_subcommand("credentials",
                                     "Check role directories of make-credentials.sh as the services do at start-up (identity, CA, CRL, key "
                                     "and directory modes, signatures by the permissions CA itself); exit 2 naming the file and the fault");
  sub->add_option("DIR", *dirs, "A role's credentials directory (e.g. creds/executive-1)")->required();
  return {sub, [dirs] {
            int status = kExitOk;
            for (const std::string& d : *dirs) {
              const Result<dds::Credentials> c = dds::check_credentials(d);
              if (c) {
                std::printf("%s: ok: %s, identity valid until %s\n", d.c_str(), c->subject.c_str(), c->not_after.c_str());
              } else {
                std::fprintf(stderr, "hexnav credentials: %s\n", c.error().to_string().c_str());
                status = kExitBadInput;
              }
            }
            return status;
          }};
}

}  // namespace hexnav::cli
