// The files MuJoCo reads to load a scene, for noticing that a loaded SimModel is out of date (a file watcher, a
// cache of loaded scenes): the scene, the files it includes (recursively) and the asset files (meshes, textures,
// height fields, skins) they name.
//
//   for (const std::string& file : gesture::sim::SceneFiles("robots/haru/scene.xml")) ...;  // scene.xml, haru.xml
#pragma once

#include <string>
#include <vector>

namespace gesture::sim {

// Read from the MJCF text without MuJoCo: every `file="..."` attribute outside comments. As MuJoCo 2.x resolves
// them, includes are relative to the scene's folder, and assets to <compiler meshdir/texturedir> there (else to the
// scene's folder). The scene first, then in reading order, each once; only files that exist are listed (an
// unreadable scene gives just its own path). Never throws for a bad scene: SimModel::Load reports that.
std::vector<std::string> SceneFiles(const std::string& scene_path);

}  // namespace gesture::sim
