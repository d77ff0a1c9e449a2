#include <cstdio>
#include <memory>
#include <string>

#include "commands.hpp"
#include "hexnav/common/scenario_file.hpp"
#include "hexnav/scengen/generator.hpp"
#include "support.hpp"

namespace hexnav::cli {

namespace {

struct GenerateOptions {
  scengen::GeneratorParams params;
  std::string layout = "hex";
  std::string out;
};

Result<int> run_generate(GenerateOptions o) {
  o.params.layout = o.layout == "square8" ? Layout::square8 : Layout::hex;
  if (auto ok = scengen::validate(o.params); !ok) return ok.error().within("generate");
  auto s = scengen::generate(o.params);
  if (!s) return s.error().within("generate");
  const std::string yaml = to_yaml(*s);
  if (o.out.empty() || o.out == "-") {
    std::fputs(yaml.c_str(), stdout);
    return kExitOk;
  }
  if (auto w = write_file_atomic(o.out, yaml); !w) {
    std::fprintf(stderr, "%s\n", w.error().to_string().c_str());
    return kExitBadInput;
  }
  std::fprintf(stderr, "wrote %s (%s, %d x %d, %d free cells, %zu threat zones)\n", o.out.c_str(), s->name.c_str(),
               s->map.grid().rows(), s->map.grid().cols(), s->map.free_count(), s->threats.size());
  return kExitOk;
}

}  // namespace

Command add_generate_command(CLI::App& app) {
  auto o = std::make_shared<GenerateOptions>();
  scengen::GeneratorParams& p = o->params;
  CLI::App* sub = app.add_subcommand("generate", "Write a seeded random scenario (docs/scenarios.md, Generator)");
  sub->add_option("--rows", p.rows, "Rows, 2..4096")->required()->check(CLI::Range(2, 4096));
  sub->add_option("--cols", p.cols, "Columns, 2..4096")->required()->check(CLI::Range(2, 4096));
  sub->add_option("--seed", p.seed, "Seed; the same parameters give the same file")->required();
  sub->add_option("--layout", o->layout, "hex | square8")
      ->check(CLI::IsMember({"hex", "square8"}))
      ->capture_default_str();
  sub->add_option("--spacing-m", p.spacing_m, "Centre-to-centre distance of adjacent cells, m")->capture_default_str();
  sub->add_option("--obstacle-density", p.obstacle_density, "Fraction of cells blocked, 0..0.6")->capture_default_str();
  sub->add_option("--threats", p.threat_count, "Static threat zones")->capture_default_str()->check(CLI::NonNegativeNumber);
  sub->add_option("--popups", p.popup_count, "Pop-up threats")->capture_default_str()->check(CLI::NonNegativeNumber);
  sub->add_option("--name", p.name, "Scenario name (default random-<rows>x<cols>-s<seed>)");
  sub->add_option("-o,--out", o->out, "Output YAML file (default: standard output)");
  return {sub, [o] { return run_generate(*o); }};
}

}  // namespace hexnav::cli
