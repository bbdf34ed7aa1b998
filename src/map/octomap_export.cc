#include "dep/map/octomap_export.h"

#include <fstream>
#include <iomanip>
#include <system_error>

#include "dep/core/config_error.h"
#include "dep/map/octomap_conversion.h"

namespace dep {

std::unique_ptr<octomap::OcTree> toOcTree(const OccupancyMap& map) {
  const OccupancyMapParams& p = map.params();
  auto tree = std::make_unique<octomap::OcTree>(map.resolution());
  tree->setProbHit(p.p_hit);
  tree->setProbMiss(p.p_miss);
  tree->setClampingThresMin(p.p_clamp_min);
  tree->setClampingThresMax(p.p_clamp_max);
  tree->setOccupancyThres(p.p_occupied);
  const VoxelBlockRange& range = map.range();
  const std::uint8_t* states = map.stateData();
  for (std::int64_t k = 0; k < range.count(); ++k) {
    if (states[k] == static_cast<std::uint8_t>(VoxelState::kUnknown)) continue;
    const VoxelIndex index = range.fromLinear(k);
    const Vec3 c = map.lattice().center(index);
    octomap::OcTreeKey key;
    // Both lattices are anchored at the origin with the same resolution, so the centre lands in
    // the same cell; a key outside OctoMap's +/-2^15 cell range cannot be stored.
    if (!tree->coordToKeyChecked(c.x(), c.y(), c.z(), key)) continue;
    tree->setNodeValue(key, map.logOdds(index), /*lazy_eval=*/true);
  }
  tree->updateInnerOccupancy();
  return tree;
}

namespace {

// The node data of OctoMap's .bt format, written here rather than with OcTree::writeBinary
// because the Debian liboctomap prints progress messages to stderr, and the library never prints.
// Per node: two bytes holding two bits per child (child i at bits 2*(i%4) of byte i/4): 01 free
// leaf, 10 occupied leaf, 11 inner node, 00 absent (unknown); then the inner children, in order.
void writeNode(std::ostream& out, const octomap::OcTree& tree, const octomap::OcTreeNode* node) {
  unsigned char bytes[2] = {0, 0};
  for (unsigned i = 0; i < 8; ++i) {
    if (!tree.nodeChildExists(node, i)) continue;
    const octomap::OcTreeNode* child = tree.getNodeChild(node, i);
    const unsigned code = tree.nodeHasChildren(child) ? 3u : (tree.isNodeOccupied(child) ? 2u : 1u);
    bytes[i / 4] = static_cast<unsigned char>(bytes[i / 4] | (code << (2 * (i % 4))));
  }
  out.write(reinterpret_cast<const char*>(bytes), 2);
  for (unsigned i = 0; i < 8; ++i) {
    if (tree.nodeChildExists(node, i) && tree.nodeHasChildren(tree.getNodeChild(node, i))) {
      writeNode(out, tree, tree.getNodeChild(node, i));
    }
  }
}

}  // namespace

void writeOctomapBinary(const OccupancyMap& map, const std::filesystem::path& path) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  std::unique_ptr<octomap::OcTree> tree = toOcTree(map);
  // The binary format stores free/occupied only: collapse to maximum likelihood and prune, as
  // OcTree::writeBinary does.
  tree->toMaxLikelihood();
  tree->prune();
  bool ok = false;
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (out) {
      out << "# Octomap OcTree binary file\n# written by DEP\n#\n"
          << "id " << tree->getTreeType() << "\n"
          << "size " << tree->size() << "\n"
          << "res " << std::setprecision(17) << tree->getResolution() << "\n"
          << "data\n";
      if (tree->getRoot() != nullptr) writeNode(out, *tree, tree->getRoot());
      out.flush();
      ok = static_cast<bool>(out);
    }
  }
  std::error_code ec;
  if (ok) {
    std::filesystem::rename(tmp, path, ec);
    if (!ec) return;
  }
  std::filesystem::remove(tmp, ec);
  throw ConfigError(path.string(), "cannot write the OctoMap file (is the folder writable?)");
}

}  // namespace dep
