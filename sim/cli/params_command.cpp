// `hexnav params`: the parameter tables (docs/cli.md#hexnav-params). They are the components'
// own (common/param_table.hpp); this prints them and rewrites the generated blocks of docs/.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "commands.hpp"
#include "doc_tables.hpp"
#include "support.hpp"

namespace hexnav::cli {

namespace {

struct ParamsOptions {
  std::string name;
  bool markdown = false;
  std::string update_docs;  // the repository root whose docs/ to rewrite
};

Result<std::string> read_text(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) return Error{"--update-docs", "cannot read " + file.string(), ErrorKind::io};
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

Result<int> update_docs(const std::filesystem::path& root) {
  int changed = 0;
  for (const DocTable& t : doc_tables()) {
    const std::filesystem::path file = root / t.doc;
    const Result<std::string> doc = read_text(file);
    if (!doc) return doc.error();
    const Result<std::string> updated = params::replace_docs_block(*doc, t.name, t.markdown());
    if (!updated) return Error{file.string(), "no <!-- params:" + t.name + " begin/end --> markers", ErrorKind::not_found};
    if (*updated == *doc) continue;
    const auto w = write_file_atomic(file, *updated);
    if (!w) return w.error();
    std::fprintf(stderr, "hexnav: %s: table %s updated\n", file.string().c_str(), t.name.c_str());
    ++changed;
  }
  if (changed == 0) std::fprintf(stderr, "hexnav: every docs table is up to date\n");
  return kExitOk;
}

Result<int> run_params(const ParamsOptions& o) {
  if (!o.update_docs.empty()) return update_docs(o.update_docs);
  if (o.name.empty()) {
    for (const DocTable& t : doc_tables()) std::printf("%-18s %s (%s)\n", t.name.c_str(), t.about.c_str(), t.doc.c_str());
    return kExitOk;
  }
  for (const DocTable& t : doc_tables()) {
    if (t.name != o.name) continue;
    std::fputs((o.markdown ? t.markdown() : t.text()).c_str(), stdout);
    return kExitOk;
  }
  std::string names;
  for (const DocTable& t : doc_tables()) names += (names.empty() ? "" : ", ") + t.name;
  return Error{"params", "no table '" + o.name + "' (tables: " + names + ")", ErrorKind::not_found};
}

}  // namespace

Command add_params_command(CLI::App& app) {
  auto o = std::make_shared<ParamsOptions>();
  CLI::App* sub = app.add_subcommand("params", "Show the components' parameter tables (names, units, defaults, ranges)");
  sub->add_option("TABLE", o->name, "A table (none: list them)");
  sub->add_flag("--markdown", o->markdown, "Print TABLE as the docs/ table");
  sub->add_option("--update-docs", o->update_docs, "Rewrite the generated tables in ROOT/docs/*.md from the tables")
      ->type_name("ROOT");
  return {sub, [o] { return run_params(*o); }};
}

}  // namespace hexnav::cli
