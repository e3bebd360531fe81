// Shared-node cords of a structured block (see corded_rubber.hpp).
#include "specimens/corded_rubber.hpp"

#include "specimens/meshes.hpp"

namespace calib::specimens {

CordSegments shared_node_cords(const fe::Nodes& nodes, const fe::Block& blk,
                               const models::CableLaw<double>& law,
                               const SharedNodeCordLayout& layout) {
  fe::CableSet probe("probe", law, 1.0);
  for (int kl : layer_planes(blk.spec.nz, layout.layers))
    fe::add_diagonal_cords(
        probe, nodes,
        {.ni = blk.spec.nx + 1, .nj = blk.spec.ny + 1, .k = layout.k, .stride = layout.stride},
        [&](int i, int j) { return blk.node(i, j, kl); });
  CordSegments seg;
  for (std::size_t e = 0; e < probe.size(); ++e) {
    seg.pairs.emplace_back(probe.node1(e), probe.node2(e));
    seg.lengths.push_back(probe.reference_length(e));
  }
  return seg;
}

}  // namespace calib::specimens
