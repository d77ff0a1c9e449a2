#pragma once
// The build's link graph as cmake/hexnav_link_graph.cmake writes it (one target a line: name,
// defining directory, what it links), and the dependency-direction check over it. Kept apart
// from the test so the check itself can be tested on made-up graphs.

#include <istream>
#include <map>
#include <queue>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace hexnav::test {

struct LinkTarget {
  std::string dir;                 // relative to the source tree: "components/executive/bench"
  std::vector<std::string> links;  // what it links: targets of the build, imported targets, flags
};
using LinkGraph = std::map<std::string, LinkTarget>;

// A link entry as a target name: $<LINK_ONLY:x> (a static library's private dependency) is x,
// and so is any $<COND:x>: the argument after the expression's own top-level ':'.
inline std::string link_name(std::string e) {
  while (e.size() > 3 && e.rfind("$<", 0) == 0 && e.back() == '>') {
    int depth = 0;
    std::size_t colon = std::string::npos;
    for (std::size_t i = 0; i + 1 < e.size() && colon == std::string::npos; ++i) {
      if (e[i] == '$' && e[i + 1] == '<') {
        ++depth;
        ++i;
      } else if (e[i] == '>') {
        --depth;
      } else if (e[i] == ':' && depth == 1) {
        colon = i;
      }
    }
    if (colon == std::string::npos) break;
    e = e.substr(colon + 1, e.size() - colon - 2);
  }
  return e;
}

inline LinkGraph parse_link_graph(std::istream& in) {
  LinkGraph g;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream f(line);
    std::string name, dir, links;
    if (!std::getline(f, name, '\t') || !std::getline(f, dir, '\t')) continue;
    std::getline(f, links);
    LinkTarget& t = g[name];
    t.dir = dir;
    std::istringstream l(links);
    std::string e;
    while (std::getline(l, e, ';')) {
      if (!e.empty()) t.links.push_back(link_name(e));
    }
  }
  return g;
}

inline bool under(const std::string& dir, const std::string& top) { return dir == top || dir.rfind(top + "/", 0) == 0; }

// Every target defined under one of `lower` that links, directly or through other targets, a
// target defined under one of `upper`: "components/x: a -> b -> c (sim/y)", one per target and
// upper target reached (the shortest chain; the search stops at the first upper target).
inline std::vector<std::string> upward_links(const LinkGraph& g, const std::vector<std::string>& lower,
                                             const std::vector<std::string>& upper) {
  const auto in = [](const std::string& dir, const std::vector<std::string>& tops) {
    for (const auto& t : tops)
      if (under(dir, t)) return true;
    return false;
  };
  std::vector<std::string> bad;
  for (const auto& [name, target] : g) {
    if (!in(target.dir, lower)) continue;
    std::map<std::string, std::string> parent{{name, ""}};
    std::queue<std::string> todo;
    todo.push(name);
    while (!todo.empty()) {
      const std::string at = todo.front();
      todo.pop();
      for (const std::string& next : g.at(at).links) {
        const auto it = g.find(next);
        if (it == g.end() || parent.count(next) != 0) continue;  // not ours (imported, a flag), or seen
        parent[next] = at;
        if (in(it->second.dir, upper)) {
          std::string chain = next + " (" + it->second.dir + ")";
          for (std::string p = at; !p.empty(); p = parent.at(p)) chain = p + " -> " + chain;
          bad.push_back(target.dir + ": " + chain);
        } else {
          todo.push(next);
        }
      }
    }
  }
  return bad;
}

// The shortest chain by which `from` links, directly or through targets of the build, an entry
// whose name starts with one of `forbidden` (a target of the build or an imported one:
// "yaml-cpp" matches yaml-cpp and yaml-cpp::yaml-cpp): "a -> b -> c"; empty when it does not
// (or `from` is not in the graph).
inline std::string link_chain(const LinkGraph& g, const std::string& from, const std::vector<std::string>& forbidden) {
  if (g.count(from) == 0) return "";
  const auto is_forbidden = [&](const std::string& name) {
    for (const auto& f : forbidden)
      if (name.rfind(f, 0) == 0) return true;
    return false;
  };
  std::map<std::string, std::string> parent{{from, ""}};
  std::queue<std::string> todo;
  todo.push(from);
  while (!todo.empty()) {
    const std::string at = todo.front();
    todo.pop();
    for (const std::string& next : g.at(at).links) {
      if (parent.count(next) != 0) continue;
      parent[next] = at;
      if (is_forbidden(next)) {
        std::string chain = next;
        for (std::string p = at; !p.empty(); p = parent.at(p)) chain = p + " -> " + chain;
        return chain;
      }
      if (g.count(next) != 0) todo.push(next);
    }
  }
  return "";
}

}  // namespace hexnav::test
