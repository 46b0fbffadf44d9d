#include "layering.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace gesture::layering {
namespace {

namespace fs = std::filesystem;

// One CMake command invocation: name (lowercase, as CMake compares them) and its arguments, each with its line.
struct Command {
  std::string name;
  int line = 0;
  std::vector<std::string> args;
  std::vector<int> arg_lines;
};

bool ReadText(const fs::path& path, std::string* text) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream bytes;
  bytes << in.rdbuf();
  *text = bytes.str();
  return true;
}

// The subset of the CMake language the module files use: commands, quoted and unquoted arguments, nested
// parentheses, line and bracket comments. Variables and generator expressions stay as written.
std::vector<Command> ParseCMake(const std::string& text) {
  std::vector<Command> commands;
  const size_t n = text.size();
  size_t i = 0;
  int line = 1;
  auto skip_comment = [&] {  // at '#'
    if (text.compare(i, 3, "#[[") == 0) {
      size_t end = text.find("]]", i);
      end = end == std::string::npos ? n : end + 2;
      line += static_cast<int>(std::count(text.begin() + i, text.begin() + end, '\n'));
      i = end;
      return;
    }
    while (i < n && text[i] != '\n') ++i;
  };
  while (i < n) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      ++i;
    } else if (c == '#') {
      skip_comment();
    } else if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      Command command;
      command.line = line;
      while (i < n && (std::isalnum(static_cast<unsigned char>(text[i])) || text[i] == '_')) {
        command.name += static_cast<char>(std::tolower(static_cast<unsigned char>(text[i++])));
      }
      while (i < n && (text[i] == ' ' || text[i] == '\t')) ++i;
      if (i >= n || text[i] != '(') continue;
      ++i;
      int depth = 1;
      std::string arg;
      bool in_arg = false;
      int arg_line = line;
      auto flush = [&] {
        if (!in_arg) return;
        command.args.push_back(arg);
        command.arg_lines.push_back(arg_line);
        arg.clear();
        in_arg = false;
      };
      auto start_arg = [&] {
        if (!in_arg) arg_line = line;
        in_arg = true;
      };
      while (i < n && depth > 0) {
        const char d = text[i];
        if (d == '\n') {
          flush();
          ++line;
          ++i;
        } else if (d == '#' && !in_arg) {
          skip_comment();
        } else if (d == '"') {
          start_arg();
          for (++i; i < n && text[i] != '"'; ++i) {
            if (text[i] == '\\' && i + 1 < n) ++i;
            if (text[i] == '\n') ++line;
            arg += text[i];
          }
          ++i;
        } else if (d == '(' || d == ')') {
          flush();
          depth += d == '(' ? 1 : -1;
          ++i;
        } else if (std::isspace(static_cast<unsigned char>(d))) {
          flush();
          ++i;
        } else {
          start_arg();
          arg += d;
          ++i;
        }
      }
      flush();
      commands.push_back(std::move(command));
    } else {
      ++i;
    }
  }
  return commands;
}

// foreach(var a b c) ... endforeach() over literal items: the body once per item with ${var} replaced, so
// `foreach(m core text) target_link_libraries(x PRIVATE gesture_${m}) endforeach()` reads as two links. A loop
// over a variable (IN LISTS) keeps its body once, unexpanded.
std::vector<Command> ExpandForeach(const std::vector<Command>& commands) {
  std::vector<Command> out;
  for (size_t k = 0; k < commands.size(); ++k) {
    const Command& command = commands[k];
    const bool items = command.args.size() >= 3 && command.args[1] == "IN" && command.args[2] == "ITEMS";
    const size_t first_item = items ? 3 : 1;
    if (command.name != "foreach" || command.args.size() < 2 ||
        (!items && (command.args[1] == "IN" || command.args[1] == "RANGE"))) {
      if (command.name != "foreach" && command.name != "endforeach") out.push_back(command);
      continue;
    }
    size_t end = k + 1;
    for (int depth = 1; end < commands.size(); ++end) {
      if (commands[end].name == "foreach") ++depth;
      if (commands[end].name == "endforeach" && --depth == 0) break;
    }
    const std::vector<Command> body = ExpandForeach(
        std::vector<Command>(commands.begin() + k + 1, commands.begin() + std::min(end, commands.size())));
    const std::string variable = "${" + command.args[0] + "}";
    for (size_t item = first_item; item < command.args.size(); ++item) {
      for (Command copy : body) {
        for (auto& arg : copy.args) {
          for (size_t at = arg.find(variable); at != std::string::npos; at = arg.find(variable, at)) {
            arg.replace(at, variable.size(), command.args[item]);
            at += command.args[item].size();
          }
        }
        out.push_back(std::move(copy));
      }
    }
    k = end;
  }
  return out;
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

bool StartsWith(const std::string& s, const std::string& prefix) { return s.compare(0, prefix.size(), prefix) == 0; }

std::string Stem(const std::string& file) {
  const size_t dot = file.rfind('.');
  return dot == std::string::npos ? file : file.substr(0, dot);
}

bool IsSourceFile(const std::string& name) { return EndsWith(name, ".cc") || EndsWith(name, ".h"); }

// set(NAME a b c) in `commands`; false when there is none.
bool ListVariable(const std::vector<Command>& commands, const std::string& name, std::vector<std::string>* values) {
  for (const auto& command : commands) {
    if (command.name != "set" || command.args.empty() || command.args[0] != name) continue;
    values->clear();
    for (size_t k = 1; k < command.args.size(); ++k) {
      if (command.args[k] == "CACHE" || command.args[k] == "PARENT_SCOPE") break;
      values->push_back(command.args[k]);
    }
    return true;
  }
  return false;
}

Target* FindTarget(std::vector<Target>& targets, const std::string& name) {
  for (auto& target : targets) {
    if (target.name == name) return &target;
  }
  return nullptr;
}

void ReadModuleCMake(const std::vector<Command>& commands, const std::string& cmake_file, Module* module,
                     std::vector<std::string>* problems) {
  static const std::set<std::string> kLibraryKeywords = {"STATIC", "SHARED",   "MODULE", "OBJECT",          "INTERFACE",
                                                         "ALIAS",  "IMPORTED", "GLOBAL", "EXCLUDE_FROM_ALL"};
  for (const auto& command : commands) {
    if ((command.name == "add_library" || command.name == "add_executable") && !command.args.empty()) {
      Target* target = FindTarget(module->targets, command.args[0]);
      if (target == nullptr) {
        module->targets.push_back(
            Target{.name = command.args[0], .executable = command.name == "add_executable", .line = command.line});
        target = &module->targets.back();
      }
      for (size_t k = 1; k < command.args.size(); ++k) {
        std::string source = command.args[k];
        if (kLibraryKeywords.count(source) > 0) continue;
        const std::string kHere = "${CMAKE_CURRENT_SOURCE_DIR}/";
        if (StartsWith(source, kHere)) source = source.substr(kHere.size());
        if (source.find("${") == std::string::npos && IsSourceFile(source)) target->sources.push_back(source);
      }
    } else if (command.name == "target_link_libraries" && !command.args.empty()) {
      Target* target = FindTarget(module->targets, command.args[0]);
      if (target == nullptr) {
        problems->push_back(cmake_file + ":" + std::to_string(command.line) + ": target_link_libraries(" +
                            command.args[0] + " ...) names a target this file does not declare before it");
        continue;
      }
      std::string scope = "PUBLIC";
      for (size_t k = 1; k < command.args.size(); ++k) {
        const std::string& item = command.args[k];
        if (item == "PUBLIC" || item == "PRIVATE" || item == "INTERFACE") {
          scope = item;
          continue;
        }
        if (item == "LINK_PUBLIC" || item == "LINK_PRIVATE") {
          scope = item.substr(5);
          continue;
        }
        const bool repeat = std::any_of(target->links.begin(), target->links.end(),
                                        [&](const Link& link) { return link.item == item && link.scope == scope; });
        if (!repeat) target->links.push_back(Link{.item = item, .scope = scope, .line = command.arg_lines[k]});
      }
    }
  }
  if (module->targets.empty()) problems->push_back(cmake_file + ": declares no target (add_library/add_executable)");
}

void ReadModuleFiles(const fs::path& dir, Module* module, const std::string& src_prefix,
                     std::vector<std::string>* problems) {
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    const std::string name = entry.path().filename().string();
    if (IsSourceFile(name)) module->files.push_back(fs::relative(entry.path(), dir).generic_string());
  }
  std::sort(module->files.begin(), module->files.end());
  const std::string marker = "// Module " + module->name + ": ";
  for (const auto& file : module->files) {
    std::string text;
    if (!ReadText(dir / file, &text)) {
      problems->push_back(src_prefix + file + ": cannot be read");
      continue;
    }
    std::istringstream lines(text);
    std::string line;
    for (int number = 1; std::getline(lines, line); ++number) {
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (EndsWith(file, ".h") && StartsWith(line, marker)) {
        if (!module->main_header.empty()) {
          problems->push_back(src_prefix + file + ":" + std::to_string(number) + ": a second \"" + marker +
                              "...\" line (the main header is " + module->main_header + ")");
        } else {
          module->main_header = module->name + "/" + file;
          module->owns = line.substr(marker.size());
        }
      }
      size_t k = line.find_first_not_of(" \t");
      if (k == std::string::npos || line[k] != '#') continue;
      k = line.find_first_not_of(" \t", k + 1);
      if (k == std::string::npos || line.compare(k, 7, "include") != 0) continue;
      k = line.find_first_not_of(" \t", k + 7);
      if (k == std::string::npos || line[k] != '"') continue;
      const size_t end = line.find('"', k + 1);
      if (end == std::string::npos) continue;
      module->includes.push_back(
          Include{.file = module->name + "/" + file, .line = number, .header = line.substr(k + 1, end - k - 1)});
    }
  }
  if (module->main_header.empty()) {
    problems->push_back("src/" + module->name + ": no header has a \"" + marker +
                        "<what the module owns>\" line (its main header's one-line summary; docs/architecture.md)");
  }
}

// "gesture_core" for gesture_core and $<TARGET_NAME_IF_EXISTS:gesture_core>.
std::string GestureTargetOf(const std::string& item) {
  std::string name = item;
  const std::string kIfExists = "$<TARGET_NAME_IF_EXISTS:";
  if (StartsWith(name, kIfExists) && EndsWith(name, ">")) {
    name = name.substr(kIfExists.size(), name.size() - kIfExists.size() - 1);
  }
  return StartsWith(name, "gesture_") && name.find_first_of("$<>{}") == std::string::npos ? name : "";
}

// What the table calls an external link item: PkgConfig::STB -> stb, Eigen3::Eigen -> Eigen3,
// ${TORCH_LIBRARIES} -> torch, ${GESTURE_DNNL_LIBRARY} -> dnnl.
std::string ExternalName(const std::string& item) {
  auto lower = [](std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
    return s;
  };
  auto strip_prefix = [](std::string s, const std::string& prefix) {
    return StartsWith(s, prefix) ? s.substr(prefix.size()) : s;
  };
  const size_t colons = item.find("::");
  if (colons != std::string::npos) {
    const std::string space = item.substr(0, colons);
    if (space == "PkgConfig") return lower(strip_prefix(item.substr(colons + 2), "GESTURE_"));
    return space;
  }
  if (StartsWith(item, "${") && EndsWith(item, "}")) {
    std::string name = strip_prefix(item.substr(2, item.size() - 3), "GESTURE_");
    for (const std::string suffix : {"_LIBRARIES", "_LIBRARY"}) {
      if (EndsWith(name, suffix)) name = name.substr(0, name.size() - suffix.size());
    }
    return lower(name);
  }
  return item;
}

std::string ShortName(const std::string& target) { return StartsWith(target, "gesture_") ? target.substr(8) : target; }

std::string Join(const std::vector<std::string>& items, const std::string& separator) {
  std::string out;
  for (size_t k = 0; k < items.size(); ++k) out += (k > 0 ? separator : "") + items[k];
  return out;
}

}  // namespace

std::string Link::GestureTarget() const { return GestureTargetOf(item); }

bool Link::Optional() const { return StartsWith(item, "$<TARGET_NAME_IF_EXISTS:"); }

const Target* Module::OwnerOf(const std::string& file) const {
  const std::string own_source = EndsWith(file, ".h") ? Stem(file) + ".cc" : file;
  for (const auto& target : targets) {
    if (std::find(target.sources.begin(), target.sources.end(), file) != target.sources.end()) return &target;
  }
  for (const auto& target : targets) {
    if (std::find(target.sources.begin(), target.sources.end(), own_source) != target.sources.end()) return &target;
  }
  for (const auto& target : targets) {
    if (!target.executable) return &target;
  }
  return targets.empty() ? nullptr : &targets.front();
}

SourceTree ReadSourceTree(const fs::path& root) {
  SourceTree tree;
  tree.root = root;
  const fs::path src = root / "src";
  std::string text;
  if (!ReadText(src / "CMakeLists.txt", &text)) {
    tree.problems.push_back((src / "CMakeLists.txt").string() + ": cannot be read");
    return tree;
  }
  const auto commands = ParseCMake(text);
  std::vector<std::string> order;
  std::vector<std::string> gl;
  if (!ListVariable(commands, "GESTURE_MODULES", &order)) {
    tree.problems.push_back("src/CMakeLists.txt: no set(GESTURE_MODULES ...) (every module, lowest layer first)");
  }
  if (!ListVariable(commands, "GESTURE_GL_MODULES", &gl)) {
    tree.problems.push_back("src/CMakeLists.txt: no set(GESTURE_GL_MODULES ...) (the modules that need MuJoCo/OSMesa)");
  }
  for (const auto& name : gl) {
    if (std::find(order.begin(), order.end(), name) == order.end()) {
      tree.problems.push_back("src/CMakeLists.txt: GESTURE_GL_MODULES names " + name +
                              ", which GESTURE_MODULES does not list");
    }
  }
  std::set<std::string> seen;
  for (const auto& name : order) {
    if (!seen.insert(name).second) {
      tree.problems.push_back("src/CMakeLists.txt: GESTURE_MODULES lists " + name + " twice");
      continue;
    }
    const std::string cmake_file = "src/" + name + "/CMakeLists.txt";
    if (!ReadText(root / cmake_file, &text)) {
      tree.problems.push_back("src/CMakeLists.txt: GESTURE_MODULES lists " + name + ", but " + cmake_file +
                              " cannot be read");
      continue;
    }
    Module module;
    module.name = name;
    module.gl = std::find(gl.begin(), gl.end(), name) != gl.end();
    ReadModuleCMake(ExpandForeach(ParseCMake(text)), cmake_file, &module, &tree.problems);
    ReadModuleFiles(src / name, &module, "src/" + name + "/", &tree.problems);
    tree.modules.push_back(std::move(module));
  }
  std::vector<std::string> folders;
  for (const auto& entry : fs::directory_iterator(src)) {
    if (entry.is_directory() && fs::exists(entry.path() / "CMakeLists.txt")) {
      folders.push_back(entry.path().filename().string());
    }
  }
  std::sort(folders.begin(), folders.end());
  for (const auto& folder : folders) {
    if (seen.count(folder) == 0) {
      tree.problems.push_back("src/" + folder + "/CMakeLists.txt: module " + folder +
                              " is not in GESTURE_MODULES (src/CMakeLists.txt), so it has no place in the layer order");
    }
  }
  return tree;
}

std::vector<std::string> CheckLayering(const SourceTree& tree) {
  std::vector<std::string> problems = tree.problems;
  std::map<std::string, size_t> rank;              // module -> position in the layer order
  std::map<std::string, const Module*> module_of;  // target -> module declaring it
  for (size_t k = 0; k < tree.modules.size(); ++k) {
    rank[tree.modules[k].name] = k;
    for (const auto& target : tree.modules[k].targets) module_of[target.name] = &tree.modules[k];
  }
  // Why `from` may not depend on `to`, or "" when it may.
  // A GL-free module may use a GL one through an optional link ($<TARGET_NAME_IF_EXISTS:...>) only: the cli's
  // GL subcommands exist only where GL is built.
  auto against_order = [&](const Module& from, const Module& to, bool optional) -> std::string {
    if (&from == &to) return "";
    if (rank[to.name] > rank[from.name]) {
      return to.name + " comes after " + from.name + " in the layer order (GESTURE_MODULES in src/CMakeLists.txt)";
    }
    if (to.gl && !from.gl && !optional) {
      return from.name + " is GL-free and " + to.name +
             " needs GL (GESTURE_GL_MODULES in src/CMakeLists.txt; a GL-free module uses a GL one only through "
             "$<TARGET_NAME_IF_EXISTS:...>)";
    }
    return "";
  };

  for (const auto& module : tree.modules) {
    const std::string cmake_file = "src/" + module.name + "/CMakeLists.txt";
    for (const auto& target : module.targets) {
      for (const auto& link : target.links) {
        const std::string linked = link.GestureTarget();
        if (linked.empty()) continue;
        const std::string where = cmake_file + ":" + std::to_string(link.line) + ": " + target.name + " links " +
                                  linked;
        auto found = module_of.find(linked);
        if (found == module_of.end()) {
          problems.push_back(where + ", which no module in GESTURE_MODULES declares");
          continue;
        }
        if (linked == target.name) {
          problems.push_back(where + ": a target cannot link itself");
          continue;
        }
        const std::string why = against_order(module, *found->second, link.Optional());
        if (!why.empty()) problems.push_back(where + ", and may not: " + why);
      }
    }

    for (const auto& include : module.includes) {
      const size_t slash = include.header.find('/');
      if (slash == std::string::npos) continue;
      const std::string to_name = include.header.substr(0, slash);
      if (to_name == module.name || rank.count(to_name) == 0) continue;  // own headers; not a module header
      const Module& to = tree.modules[rank[to_name]];
      const Target* owner = to.OwnerOf(include.header.substr(slash + 1));
      const std::string file = include.file.substr(module.name.size() + 1);
      const Target* from = module.OwnerOf(file);
      if (owner == nullptr || from == nullptr) continue;  // a module without targets, reported above
      const std::string where = "src/" + include.file + ":" + std::to_string(include.line) + ": #include \"" +
                                include.header + "\"";

      const Link* link = nullptr;
      for (const auto& candidate : from->links) {
        if (candidate.GestureTarget() != owner->name) continue;
        if (link == nullptr || candidate.scope != "PRIVATE") link = &candidate;
      }
      // Without a link, say how to add one: optional where only an optional link is allowed.
      const bool only_optional = to.gl && !module.gl;
      const std::string why = against_order(module, to, link == nullptr || link->Optional());
      if (!why.empty()) {
        problems.push_back(where + ": " + from->name + (link ? " links " : " does not link ") + owner->name +
                           ", and may not: " + why);
      } else if (link == nullptr) {
        problems.push_back(where + ": " + from->name + " does not link " + owner->name + " directly; add " +
                           (only_optional ? "$<TARGET_NAME_IF_EXISTS:" + owner->name + "> (" + module.name +
                                                " is GL-free, " + to.name + " needs GL)"
                                          : "it") +
                           " to " + from->name + "'s target_link_libraries in " + cmake_file);
      } else if (EndsWith(file, ".h") && !from->executable && link->scope == "PRIVATE") {
        problems.push_back(where + ": a header's includes are part of its target's interface, but " + from->name +
                           " links " + owner->name + " PRIVATE (" + cmake_file + ":" + std::to_string(link->line) +
                           "); make it PUBLIC");
      }
    }
  }
  return problems;
}

std::string ModuleTable(const SourceTree& tree) {
  std::ostringstream out;
  out << "| module | target(s) | links | owns |\n";
  out << "|---|---|---|---|\n";
  for (const auto& module : tree.modules) {
    std::string name_cell = "`" + module.name + "`";
    if (!module.main_header.empty()) name_cell = "[" + name_cell + "](../src/" + module.main_header + ")";
    if (module.gl) name_cell += " (GL)";
    std::vector<std::string> targets;
    std::vector<std::string> links;
    for (const auto& target : module.targets) {
      targets.push_back(target.name + (target.executable ? " (executable)" : ""));
      std::vector<std::string> internal;
      std::vector<std::string> external;
      for (const auto& link : target.links) {
        const std::string linked = link.GestureTarget();
        std::vector<std::string>& group = linked.empty() ? external : internal;
        const std::string shown = linked.empty() ? ExternalName(link.item) : ShortName(linked);
        if (std::find(group.begin(), group.end(), shown) == group.end()) group.push_back(shown);
      }
      std::string cell = Join(internal, ", ");
      if (!external.empty()) cell += (cell.empty() ? "" : "; ") + Join(external, ", ");
      if (cell.empty()) cell = "-";
      if (module.targets.size() > 1) cell = ShortName(target.name) + ": " + cell;
      links.push_back(cell);
    }
    std::string owns;
    for (const char c : module.owns) owns += c == '|' ? std::string("\\|") : std::string(1, c);
    out << "| " << name_cell << " | " << Join(targets, ", ") << " | " << Join(links, "<br>") << " | " << owns << " |\n";
  }
  return out.str();
}

namespace {

// Byte offsets just past the begin marker's line and at the start of the end marker's line.
bool TableSpan(const std::string& doc, size_t* begin, size_t* end, std::string* problem) {
  auto line_start = [&](const std::string& marker) -> size_t {
    for (size_t at = doc.find(marker); at != std::string::npos; at = doc.find(marker, at + 1)) {
      if (at == 0 || doc[at - 1] == '\n') return at;
    }
    return std::string::npos;
  };
  const size_t b = line_start(kTableBegin);
  const size_t e = line_start(kTableEnd);
  if (b == std::string::npos || e == std::string::npos || e < b) {
    if (problem != nullptr) {
      *problem = std::string("no line starting with \"") + kTableBegin + "\" followed by one starting with \"" +
                 kTableEnd + "\"";
    }
    return false;
  }
  const size_t after_begin = doc.find('\n', b);
  *begin = after_begin == std::string::npos || after_begin > e ? e : after_begin + 1;
  *end = e;
  return true;
}

}  // namespace

bool ReplaceModuleTable(const std::string& doc, const std::string& table, std::string* out, std::string* problem) {
  size_t begin = 0;
  size_t end = 0;
  if (!TableSpan(doc, &begin, &end, problem)) return false;
  *out = doc.substr(0, begin) + table + doc.substr(end);
  return true;
}

std::string CurrentModuleTable(const std::string& doc) {
  size_t begin = 0;
  size_t end = 0;
  if (!TableSpan(doc, &begin, &end, nullptr)) return "";
  return doc.substr(begin, end - begin);
}

}  // namespace gesture::layering
