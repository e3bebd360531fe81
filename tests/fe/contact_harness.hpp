// Point masses under a body force for the contact tests: a ForceSet that adds lumped masses and
// m g with its external work booked trapezoidally (docs/theory.md 6.5).
#pragma once

#include "calib/fe/nodes.hpp"
#include "calib/fe/mesh.hpp"

#include <array>
#include <string>
#include <vector>

namespace calib::fe::test {

class PointMasses final : public ForceSet {
 public:
  PointMasses(NodeSet nodes, double mass, std::array<double, 3> g)
      : nodes_(std::move(nodes)), m_(mass), g_(g) {}
  std::string name() const override { return "point masses"; }
  void add_mass(std::vector<double>& m) const override {
    for (Index i : nodes_) m[i] += m_;
  }
  void add_forces(Nodes& nodes, double, double dt, EnergyIncrement& de) override {
    for (Index i : nodes_)
      for (int d = 0; d < 3; ++d) {
        nodes.f[d][i] += m_ * g_[d];
        de.external += m_ * g_[d] * nodes.v[d][i] * dt;  // constant force: trapezoid = F . du
      }
  }
  double stable_dt(const Nodes&) const override { return 1e300; }

 private:
  NodeSet nodes_;
  double m_;
  std::array<double, 3> g_;
};

// Gravity on nodes that already carry mass (e.g. a hex block): f_i = m_i g with the lumped mass
// the model assembled (Nodes::m, after initialize()); adds no mass of its own.
class Gravity final : public ForceSet {
 public:
  Gravity(NodeSet nodes, std::array<double, 3> g) : nodes_(std::move(nodes)), g_(g) {}
  std::string name() const override { return "gravity"; }
  void add_mass(std::vector<double>&) const override {}
  void add_forces(Nodes& nodes, double, double dt, EnergyIncrement& de) override {
    for (Index i : nodes_)
      for (int d = 0; d < 3; ++d) {
        nodes.f[d][i] += nodes.m[i] * g_[d];
        de.external += nodes.m[i] * g_[d] * nodes.v[d][i] * dt;
      }
  }
  double stable_dt(const Nodes&) const override { return 1e300; }

 private:
  NodeSet nodes_;
  std::array<double, 3> g_;
};

}  // namespace calib::fe::test
