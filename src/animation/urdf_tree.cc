#include "animation/urdf_tree.h"

#include <urdf_parser/urdf_parser.h>

#include <set>
#include <vector>

#include "core/error.h"

namespace gesture::animation {

urdf::ModelInterfaceSharedPtr ParseUrdfTree(const std::string& urdf_xml, const std::string& source) {
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(urdf_xml);
  } catch (const std::exception& e) {
    throw Error("robot.urdf", std::string("cannot parse URDF: ") + e.what(), {.file = source});
  }
  if (!model || !model->getRoot()) {
    throw Error("robot.urdf", "cannot parse URDF (urdfdom rejected it; see its message above)", {.file = source});
  }
  std::set<const urdf::Link*> reached;
  std::vector<const urdf::Link*> todo = {model->getRoot().get()};
  while (!todo.empty()) {
    const urdf::Link* link = todo.back();
    todo.pop_back();
    if (!reached.insert(link).second) continue;
    for (const auto& child : link->child_links) todo.push_back(child.get());
  }
  for (const auto& [name, link] : model->links_) {
    if (!link || reached.count(link.get())) continue;
    const std::string joint = link->parent_joint ? link->parent_joint->name : std::string();
    for (auto& [other_name, other] : model->links_)  // cut the loop's shared_ptr edges, or its links leak
      if (other) other->child_links.clear(), other->child_joints.clear();
    throw Error("robot.urdf",
                "link '" + name + "' is not reachable from the root link '" + model->getRoot()->name + "'" +
                    (joint.empty() ? std::string() : " (joint '" + joint + "' closes a loop)") +
                    "; a URDF must be one tree",
                {.file = source});
  }
  return model;
}

}  // namespace gesture::animation
