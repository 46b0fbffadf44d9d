#include "layering.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "support/temp_dir.h"

namespace gesture::layering {
namespace {

std::string Lines(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& line : lines) out += line + "\n";
  return out;
}

// A small source tree with the project's shape: GL-free core and text, GL sim, a GL batch module with a GL-free
// data target, and a cli executable whose command files are not listed in its CMakeLists.txt.
class SmallTree {
 public:
  SmallTree() : root_(testing::TempDir("layering")) {
    Write("src/CMakeLists.txt",
          "# every module, lowest first\n"
          "set(GESTURE_MODULES core text sim batch cli)\n"
          "set(GESTURE_GL_MODULES sim batch)\n");
    Write("src/core/CMakeLists.txt", "add_library(gesture_core STATIC error.cc)\n");
    Write("src/core/error.h", "// Module core: errors.\n#pragma once\n");
    Write("src/core/error.cc", "#include \"core/error.h\"\n");
    Write("src/text/CMakeLists.txt",
          "add_library(gesture_text STATIC words.cc)\n"
          "target_link_libraries(gesture_text PUBLIC gesture_core PRIVATE ICU::uc)\n");
    Write("src/text/words.h", "// Module text: words.\n#pragma once\n#include \"core/error.h\"\n");
    Write("src/text/words.cc", "#include \"text/words.h\"\n");
    Write("src/sim/CMakeLists.txt",
          "add_library(gesture_sim STATIC sim.cc)\n"
          "target_link_libraries(gesture_sim PUBLIC gesture_core PRIVATE mujoco::mujoco)\n");
    Write("src/sim/sim.h", "// Module sim: the simulation.\n#pragma once\n");
    Write("src/sim/sim.cc", "#include \"sim/sim.h\"\n#include \"core/error.h\"\n");
    Write("src/batch/CMakeLists.txt",
          "add_library(gesture_batch_data STATIC manifest.cc)  # GL-free part\n"
          "target_link_libraries(gesture_batch_data PUBLIC gesture_text)\n"
          "add_library(gesture_batch STATIC run.cc)\n"
          "target_link_libraries(gesture_batch PUBLIC gesture_batch_data gesture_sim\n"
          "                      PRIVATE gesture_core)\n");
    Write("src/batch/manifest.h", "// Module batch: manifests | runs.\n#pragma once\n#include \"text/words.h\"\n");
    Write("src/batch/manifest.cc", "#include \"batch/manifest.h\"\n");
    Write("src/batch/run.h", "#pragma once\n#include \"batch/manifest.h\"\n");
    Write("src/batch/run.cc", "#include \"batch/run.h\"\n#include \"sim/sim.h\"\n  #  include \"core/error.h\"\n");
    Write("src/cli/CMakeLists.txt",
          "file(GLOB COMMANDS cmd_*.cc)\n"
          "add_executable(gesture main.cc ${COMMANDS})\n"
          "target_link_libraries(gesture PRIVATE gesture_core $<TARGET_NAME_IF_EXISTS:gesture_batch> CLI11::CLI11)\n");
    Write("src/cli/command.h", "// Module cli: the executable.\n#pragma once\n");
    Write("src/cli/main.cc", "#include \"cli/command.h\"\n#include \"core/error.h\"\n");
    Write("src/cli/cmd_run.cc", "#include \"batch/run.h\"\n#include <vector>\n");
  }

  void Write(const std::string& path, const std::string& text) {
    const auto full = std::filesystem::path(root_) / path;
    std::filesystem::create_directories(full.parent_path());
    testing::WriteBytes(full.string(), text);
  }

  std::vector<std::string> Problems() const { return CheckLayering(ReadSourceTree(root_)); }
  std::string Table() const { return ModuleTable(ReadSourceTree(root_)); }

 private:
  std::string root_;
};

TEST(LayeringTest, TreeFollowingItsLayeringHasNoProblems) { EXPECT_EQ(Lines(SmallTree().Problems()), ""); }

TEST(LayeringTest, IncludeOfAModuleLinkedOnlyThroughAnotherNamesFileLineAndTheMissingLink) {
  SmallTree tree;
  tree.Write("src/batch/manifest.cc", "#include \"batch/manifest.h\"\n#include \"core/error.h\"\n");
  EXPECT_EQ(Lines(tree.Problems()),
            "src/batch/manifest.cc:2: #include \"core/error.h\": gesture_batch_data does not link gesture_core "
            "directly; add it to gesture_batch_data's target_link_libraries in src/batch/CMakeLists.txt\n");
}

TEST(LayeringTest, EachFileIsCheckedAgainstTheTargetThatCompilesIt) {
  SmallTree tree;
  // run.cc (gesture_batch) may include sim; manifest.cc (gesture_batch_data) may not, in the same module.
  tree.Write("src/batch/manifest.cc", "#include \"batch/manifest.h\"\n#include \"sim/sim.h\"\n");
  EXPECT_EQ(Lines(tree.Problems()),
            "src/batch/manifest.cc:2: #include \"sim/sim.h\": gesture_batch_data does not link gesture_sim "
            "directly; add it to gesture_batch_data's target_link_libraries in src/batch/CMakeLists.txt\n");
}

TEST(LayeringTest, HeaderOfAModuleWithTwoTargetsBelongsToTheTargetOfItsSource) {
  SmallTree tree;
  // run.h is gesture_batch's (run.cc); the cli links gesture_batch, a manifest user would need gesture_batch_data.
  tree.Write("src/cli/cmd_manifest.cc", "#include \"batch/manifest.h\"\n");
  EXPECT_EQ(Lines(tree.Problems()),
            "src/cli/cmd_manifest.cc:1: #include \"batch/manifest.h\": gesture does not link gesture_batch_data "
            "directly; add $<TARGET_NAME_IF_EXISTS:gesture_batch_data> (cli is GL-free, batch needs GL) to "
            "gesture's target_link_libraries in src/cli/CMakeLists.txt\n");
}

TEST(LayeringTest, IncludeAgainstTheLayerOrderFails) {
  SmallTree tree;
  tree.Write("src/text/words.cc", "#include \"text/words.h\"\n#include \"sim/sim.h\"\n");
  EXPECT_EQ(Lines(tree.Problems()),
            "src/text/words.cc:2: #include \"sim/sim.h\": gesture_text does not link gesture_sim, and may not: sim "
            "comes after text in the layer order (GESTURE_MODULES in src/CMakeLists.txt)\n");
}

TEST(LayeringTest, LinkAgainstTheLayerOrderFails) {
  SmallTree tree;
  tree.Write("src/core/CMakeLists.txt",
             "add_library(gesture_core STATIC error.cc)\ntarget_link_libraries(gesture_core PRIVATE gesture_text)\n");
  EXPECT_EQ(Lines(tree.Problems()),
            "src/core/CMakeLists.txt:2: gesture_core links gesture_text, and may not: text comes after core in the "
            "layer order (GESTURE_MODULES in src/CMakeLists.txt)\n");
}

TEST(LayeringTest, GlFreeModuleMayNotDependOnAGlModuleEvenAfterIt) {
  SmallTree tree;
  tree.Write("src/CMakeLists.txt", "set(GESTURE_MODULES core sim text batch cli)\nset(GESTURE_GL_MODULES sim batch)\n");
  tree.Write("src/text/CMakeLists.txt",
             "add_library(gesture_text STATIC words.cc)\n"
             "target_link_libraries(gesture_text PUBLIC gesture_core\n  gesture_sim)\n");
  EXPECT_EQ(Lines(tree.Problems()),
            "src/text/CMakeLists.txt:3: gesture_text links gesture_sim, and may not: text is GL-free and sim needs GL "
            "(GESTURE_GL_MODULES in src/CMakeLists.txt; a GL-free module uses a GL one only through "
            "$<TARGET_NAME_IF_EXISTS:...>)\n");
}

TEST(LayeringTest, HeaderIncludeNeedsAPublicLink) {
  SmallTree tree;
  tree.Write("src/batch/run.h", "#pragma once\n#include \"batch/manifest.h\"\n#include \"core/error.h\"\n");
  EXPECT_EQ(Lines(tree.Problems()),
            "src/batch/run.h:3: #include \"core/error.h\": a header's includes are part of its target's interface, "
            "but gesture_batch links gesture_core PRIVATE (src/batch/CMakeLists.txt:5); make it PUBLIC\n");
}

TEST(LayeringTest, LinkToAnUndeclaredTargetFails) {
  SmallTree tree;
  tree.Write("src/sim/CMakeLists.txt",
             "add_library(gesture_sim STATIC sim.cc)\ntarget_link_libraries(gesture_sim PUBLIC gesture_core "
             "gesture_physics)\n");
  EXPECT_EQ(Lines(tree.Problems()),
            "src/sim/CMakeLists.txt:2: gesture_sim links gesture_physics, which no module in GESTURE_MODULES "
            "declares\n");
}

TEST(LayeringTest, EveryModuleFolderNeedsAPlaceInTheOrderAndAMainHeader) {
  SmallTree tree;
  tree.Write("src/extra/CMakeLists.txt", "add_library(gesture_extra STATIC extra.cc)\n");
  tree.Write("src/text/words.h", "#pragma once\n#include \"core/error.h\"\n");
  tree.Write("src/sim/pose.h", "// Module sim: poses.\n#pragma once\n");
  EXPECT_EQ(Lines(tree.Problems()),
            "src/text: no header has a \"// Module text: <what the module owns>\" line (its main header's one-line "
            "summary; docs/architecture.md)\n"
            "src/sim/sim.h:1: a second \"// Module sim: ...\" line (the main header is sim/pose.h)\n"
            "src/extra/CMakeLists.txt: module extra is not in GESTURE_MODULES (src/CMakeLists.txt), so it has no "
            "place in the layer order\n");
}

TEST(LayeringTest, MissingLayerOrderIsAProblem) {
  SmallTree tree;
  tree.Write("src/CMakeLists.txt", "set(GESTURE_GL_MODULES sim)\n");
  const auto problems = tree.Problems();
  ASSERT_FALSE(problems.empty());
  EXPECT_EQ(problems[0], "src/CMakeLists.txt: no set(GESTURE_MODULES ...) (every module, lowest layer first)");
}

TEST(LayeringTest, ModuleTableListsTargetsDirectLinksAndWhatEachModuleOwns) {
  EXPECT_EQ(
      SmallTree().Table(),
      "| module | target(s) | links | owns |\n"
      "|---|---|---|---|\n"
      "| [`core`](../src/core/error.h) | gesture_core | - | errors. |\n"
      "| [`text`](../src/text/words.h) | gesture_text | core; ICU | words. |\n"
      "| [`sim`](../src/sim/sim.h) (GL) | gesture_sim | core; mujoco | the simulation. |\n"
      "| [`batch`](../src/batch/manifest.h) (GL) | gesture_batch_data, gesture_batch | batch_data: text<br>batch: "
      "batch_data, sim, core | manifests \\| runs. |\n"
      "| [`cli`](../src/cli/command.h) | gesture (executable) | core, batch; CLI11 | the executable. |\n");
}

TEST(LayeringTest, ReplaceModuleTableRewritesOnlyBetweenTheMarkers) {
  const std::string doc = "# Doc\n<!-- module-table:begin (generated) -->\nold\n<!-- module-table:end -->\nprose\n";
  std::string out;
  std::string problem;
  ASSERT_TRUE(ReplaceModuleTable(doc, "| new |\n", &out, &problem));
  EXPECT_EQ(out, "# Doc\n<!-- module-table:begin (generated) -->\n| new |\n<!-- module-table:end -->\nprose\n");
  EXPECT_EQ(CurrentModuleTable(out), "| new |\n");
  EXPECT_FALSE(ReplaceModuleTable("# Doc\n<!-- module-table:end -->\n", "x", &out, &problem));
  EXPECT_EQ(
      problem,
      "no line starting with \"<!-- module-table:begin\" followed by one starting with \"<!-- module-table:end\"");
}

// The real tree: every link and include of src/ against src/CMakeLists.txt's layer order.
TEST(LayeringTest, SourceTreeFollowsItsLayering) {
  const auto tree = ReadSourceTree(GESTURE_SOURCE_ROOT);
  EXPECT_GE(tree.modules.size(), 2u);
  const auto problems = CheckLayering(tree);
  for (const auto& problem : problems) ADD_FAILURE() << problem;
  EXPECT_TRUE(problems.empty()) << problems.size()
                                << " layering problem(s): fix each include or link named above "
                                   "(docs/architecture.md#layering)";
}

TEST(LayeringTest, ArchitectureDocModuleTableIsGenerated) {
  const auto tree = ReadSourceTree(GESTURE_SOURCE_ROOT);
  const std::string path = std::string(GESTURE_SOURCE_ROOT) + "/docs/architecture.md";
  std::ifstream in(path, std::ios::binary);
  std::ostringstream doc;
  doc << in.rdbuf();
  std::string updated;
  std::string problem;
  ASSERT_TRUE(ReplaceModuleTable(doc.str(), ModuleTable(tree), &updated, &problem)) << path << ": " << problem;
  const std::string current = CurrentModuleTable(doc.str());
  const std::string generated = ModuleTable(tree);
  if (current == generated) return;
  auto split = [](const std::string& text) {
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
  };
  const auto was = split(current);
  const auto wanted = split(generated);
  size_t line = 0;
  while (line < was.size() && line < wanted.size() && was[line] == wanted[line]) ++line;
  ADD_FAILURE() << path << ": the module table differs from the one generated from src/; regenerate it with: "
                << GESTURE_LAYERING_WRITE_COMMAND << "\n  table line " << line + 1
                << " is:     " << (line < was.size() ? was[line] : "(none)")
                << "\n  generated, it is: " << (line < wanted.size() ? wanted[line] : "(none)");
}

}  // namespace
}  // namespace gesture::layering
