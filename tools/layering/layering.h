// The project's layering as data read from the source tree, the check that enforces it, and the module table of
// docs/architecture.md generated from it. GL-free, standard library only.
//
// What it reads (all paths relative to the source root):
//   src/CMakeLists.txt          set(GESTURE_MODULES ...): every module, lowest layer first; a module may link or
//                               include only modules before it. set(GESTURE_GL_MODULES ...): the ones that need
//                               MuJoCo/OSMesa; no other module may depend on them.
//   src/<module>/CMakeLists.txt add_library/add_executable (the targets and the sources each lists) and
//                               target_link_libraries (PUBLIC/PRIVATE/INTERFACE items, gesture_* or external).
//   src/<module>/**.{h,cc}      every `#include "<module>/<file>"`, and the one header whose comment has a line
//                               `// Module <module>: <what the module owns>` (the module's main header).
//
// Usage:
//   auto tree = gesture::layering::ReadSourceTree(root);
//   for (const auto& problem : gesture::layering::CheckLayering(tree)) std::cerr << problem << "\n";
//   std::string table = gesture::layering::ModuleTable(tree);
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace gesture::layering {

// One item of a target_link_libraries call.
struct Link {
  std::string item;   // as written: gesture_core, $<TARGET_NAME_IF_EXISTS:gesture_train>, PkgConfig::STB
  std::string scope;  // PUBLIC, PRIVATE or INTERFACE (items before any keyword count as PUBLIC)
  int line = 0;       // in the module's CMakeLists.txt

  // The gesture_* target this item names (also inside $<TARGET_NAME_IF_EXISTS:...>), or "" for an external one.
  std::string GestureTarget() const;
  // Linked only where the target exists ($<TARGET_NAME_IF_EXISTS:...>): GL modules from the cli, train from bench.
  bool Optional() const;
};

struct Target {
  std::string name;
  bool executable = false;
  int line = 0;                      // of its add_library/add_executable
  std::vector<std::string> sources;  // files named in add_library/add_executable, relative to the module folder
  std::vector<Link> links;           // every target_link_libraries item, in order, repeats dropped
};

struct Include {
  std::string file;  // relative to src/: text/words.cc
  int line = 0;
  std::string header;  // as written: render/renderer.h
};

struct Module {
  std::string name;
  bool gl = false;                 // listed in GESTURE_GL_MODULES
  std::vector<Target> targets;     // in declaration order; one name declared twice (if/else) is one target
  std::vector<std::string> files;  // .h and .cc files relative to the module folder, sorted
  std::vector<Include> includes;   // quoted includes of every file, in file and line order
  std::string main_header;         // relative to src/: text/words.h ("" when none has the line)
  std::string owns;                // the text after "// Module <name>: " in the main header

  // The target that compiles `file` (relative to the module folder): the one whose sources list it or, for a
  // header, its .cc; otherwise the module's first library target (first target when it has no library).
  const Target* OwnerOf(const std::string& file) const;
};

struct SourceTree {
  std::filesystem::path root;
  std::vector<Module> modules;        // in layer order
  std::vector<std::string> problems;  // what could not be read as the layering expects
};

// Reads the layer order, every module's CMakeLists.txt and every header and source under src/.
SourceTree ReadSourceTree(const std::filesystem::path& root);

// One line per problem ("src/text/words.cc:3: #include \"render/renderer.h\": ..."), empty when the tree follows
// its layering: every included header of another module is owned by a target that the including file's target
// links directly (PUBLIC or INTERFACE when the including file is a library's header), and every link and include
// goes to a module earlier in GESTURE_MODULES, never from a GL-free module to a GL one except through an optional
// link. Includes tree.problems.
std::vector<std::string> CheckLayering(const SourceTree& tree);

// The module table of docs/architecture.md: module | target(s) | links | owns, one row per module in layer order.
std::string ModuleTable(const SourceTree& tree);

inline constexpr const char* kTableBegin = "<!-- module-table:begin";
inline constexpr const char* kTableEnd = "<!-- module-table:end";

// `doc` with the lines between the line starting with kTableBegin and the line starting with kTableEnd replaced
// by `table`. Returns false (and says why in *problem) when either marker is missing or they are out of order.
bool ReplaceModuleTable(const std::string& doc, const std::string& table, std::string* out, std::string* problem);

// The text between the two markers ("" when they are missing).
std::string CurrentModuleTable(const std::string& doc);

}  // namespace gesture::layering
