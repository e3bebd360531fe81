// *CONTACT_NODES_TO_SURFACE, penalty form, with Coulomb friction (docs/theory.md 7.1-7.4):
// slave nodes against bilinear master segments of shells, contact on either side of the shell
// with the thickness offset +-t/2 (7.1 step 3).
//
// Per cycle (a ForceSet, evaluated at x^n with v^(n-1/2) and dt^(n-1/2)):
//   search   a slave is projected on the segments whose current bounding box, inflated by
//            1.25 (t/2 + release depth), holds it (ascending segment order), found through a
//            uniform grid (7.1 step 1) of the boxes inflated by that plus a skin of half the
//            reach, rebuilt only when a master node has moved more than the skin since the
//            last build (Verlet-list idea: the grid then still lists every such segment); a
//            dense bucket grid (counting sort, CSR) over the covered cells, no allocation once
//            sized (a sorted (cell key, segment) list is the fallback when the boxes are spread
//            over far more cells than they fill);
//   project  closest point on the bilinear segment by Newton on (x_s - x(xi,eta)).x_xi = 0,
//            .x_eta = 0; accepted inside |xi|, |eta| <= 1 + 1e-6; the smallest |distance| wins;
//            if none holds it (a slave over a convex edge projects just outside both segments),
//            the one overshooting least, across interior edges only and by < kGapExcess, with the
//            foot clamped onto that edge (edge contact; the plate's free border stays open);
//   gap      g = side (n . (x_s - x_c)) - t/2, side = the side of the mid-surface the slave was on
//            when last outside the shell (so a node cannot be pushed through a thin plate);
//            contact while -release < g < 0;
//   normal   f_s = k (-g) side n on the slave, -N_I(xi, eta) f_s on the master nodes (7.1 step 4);
//   friction tangential spring with return (7.3): f* = f_t(rotated into the tangent plane)
//            - k de, de = relative tangential velocity x dt; |f_t| <= mu |f_n|,
//            mu = FD + (FS - FD) exp(-DC |v_t|), optionally <= VC A_segment;
//   VDC      optional normal damping -VDC/100 2 sqrt(k m*) v_n while in contact (compressive only).
// Penalty k (7.2): master k_m = SLSFAC SFM K_m A / max diagonal (shell segment); slave
// k_s = SLSFAC SFS k_node (given per slave node, e.g. solid_face_stiffness(): K A^2 / V);
// PenaltySide chooses master, slave or the smaller (default, 10.3). SOFT = 1: k = max(k0, SOFSCL
// 0.5 m* / dt0^2) with m* = min(slave mass, N_I-weighted master mass), dt0 the first step.
// Energies (7.4): the work of all contact forces on the nodes, trapezoidal like every force
// (6.5), booked as `contact` ("sliding energy" = normal spring energy + friction work);
// friction_energy() is the friction part (1/2 (f_t^(n-1) + f_t^n) . de), normal_energy() the rest.
#pragma once

#include "calib/fe/mesh.hpp"
#include "calib/fe/nodes.hpp"
#include "calib/fe/shell.hpp"

#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace calib::fe {

enum class PenaltySide { master, slave, min };

struct ContactOptions {
  double slsfac = 0.1;  // *CONTROL_CONTACT SLSFAC
  double sfs = 1.0, sfm = 1.0;
  PenaltySide side = PenaltySide::min;
  int soft = 0;  // 0 or 1
  double sofscl = 0.1;
  double fs = 0.0, fd = 0.0, dc = 0.0, vc = 0.0;  // friction, card 2 (Coulomb: FS = FD, DC = 0)
  double vdc = 0.0;  // normal viscous damping, % of critical 2 sqrt(k m*) (card 2 VDC)
  bool ignore_thickness = false;
  double release_depth =
      0.0;  // mm; 0: the master thickness (or half a segment size when thickness ignored)
  bool limit_time_step = false;  // include 2 sqrt(m_s / k) of the active springs in stable_dt (6.3)
};

struct MasterSurface {
  QuadConnectivity segments;      // counter-clockwise from the +normal side
  std::vector<double> thickness;  // per segment, mm
  double bulk_modulus = 0.0;      // MPa, of the master material (for k_m)
};

// The mid-surface segments of a shell set, its thickness and bulk modulus E / (3 (1 - 2 nu)).
MasterSurface shell_master_surface(const ShellSet& shells);
// Slave nodal stiffness base K A^2 / V of the solid face carrying each node (7.2), the largest
// over the faces listed (faces: quads of hex faces with the volume of their hex).
std::vector<double> solid_face_stiffness(const Nodes& nodes, const NodeSet& slaves,
                                         const QuadConnectivity& faces,
                                         const std::vector<double>& face_volume,
                                         double bulk_modulus);

// The tangential force update of 7.3 for one slave in contact: the previous tangential force
// ft_old rotated into the current tangent plane (unit normal nn) with its length kept, minus the
// elastic trial k vt dt of the tangential spring (vt: relative tangential velocity), scaled back
// onto the Coulomb limit fy when longer.
struct FrictionUpdate {
  double rotated[3];      // ft_old in the current tangent plane, |ft_old| long
  double force[3];        // the new tangential force
  bool sticking = false;  // the trial force stayed inside the cone (|f*| <= fy)
  double work = 0.0;      // 1/2 (rotated + force) . vt dt: its work on the relative motion (7.4)
};

inline FrictionUpdate update_friction(const double ft_old[3], const double nn[3],
                                      const double vt[3], double k, double dt, double fy) {
  auto dot = [](const double* a, const double* b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  };
  FrictionUpdate u;
  const double old_len = std::sqrt(dot(ft_old, ft_old));
  double* fo = u.rotated;
  const double fon = dot(ft_old, nn);
  for (int d = 0; d < 3; ++d) fo[d] = ft_old[d] - fon * nn[d];
  const double lo = std::sqrt(dot(fo, fo));
  if (lo > 0)
    for (int d = 0; d < 3; ++d) fo[d] *= old_len / lo;
  double* ft = u.force;
  for (int d = 0; d < 3; ++d) ft[d] = fo[d] - k * vt[d] * dt;
  const double lf = std::sqrt(dot(ft, ft));
  u.sticking = !(lf > fy);
  if (lf > fy && lf > 0)
    for (int d = 0; d < 3; ++d) ft[d] *= fy / lf;
  double fsum[3];
  for (int d = 0; d < 3; ++d) fsum[d] = 0.5 * (fo[d] + ft[d]);
  u.work = dot(fsum, vt) * dt;
  return u;
}

class NodeToSurfaceContact final : public ForceSet {
 public:
  // slave_stiffness: per slave node (same order as `slaves`) the base k_node before SLSFAC SFS;
  // empty = not available (then the master stiffness is used whatever PenaltySide says).
  NodeToSurfaceContact(std::string name, NodeSet slaves, std::vector<double> slave_stiffness,
                       MasterSurface master, ContactOptions options);

  std::string name() const override { return name_; }
  void add_mass(std::vector<double>&) const override {}
  void add_forces(Nodes& nodes, double t, double dt, EnergyIncrement& de) override;
  double stable_dt(const Nodes&) const override {
    return opt_.limit_time_step ? spring_dt_ : 1e300;
  }
  std::string stable_dt_detail() const override { return "contact spring 2 sqrt(m / k)"; }
  const ContactOptions& options() const { return opt_; }

  double sliding_energy() const { return e_total_; }
  double friction_energy() const { return e_fric_; }
  double normal_energy() const { return e_total_ - e_fric_; }
  double max_penetration() const { return max_pen_; }              // mm, over the run
  double max_penetration_ratio() const { return max_pen_ratio_; }  // penetration / master thickness
  double penetration(std::size_t k) const { return state_[k].pen; }  // current, slave k (0 if none)
  int active() const { return active_; }
  std::array<double, 3> slave_force() const {
    return fsum_;
  }                                                // total contact force on the slaves, N
  double spring_dt() const { return spring_dt_; }  // smallest 2 sqrt(m / k) this cycle
  const NodeSet& slaves() const { return slaves_; }
  // This cycle's split of slave_force() (N): the normal (penalty + VDC) and the tangential
  // (friction) parts, and the friction state of the active slaves: the normal force carried by
  // slaves whose trial tangential force stayed inside the Coulomb cone (sticking: |f*| <= mu f_n,
  // 7.3), the normal force of all active slaves, and sum f_n |v_t| (a normal-force-weighted slip
  // speed is slip_weighted() / normal_total(), mm/ms = m/s).
  std::array<double, 3> normal_force() const { return fnsum_; }
  std::array<double, 3> tangential_force() const { return ftsum_; }
  double normal_sticking() const { return fn_stick_; }
  double normal_total() const { return fn_all_; }
  double slip_weighted() const { return slip_w_; }
  long grid_builds() const { return grid_builds_; }  // search-grid rebuilds so far (skin used up)
  // Slave-cycles in contact through the convex-edge gap fallback so far (project: no segment
  // holds the slave, one overshoots by < kGapExcess across interior edges only).
  long gap_contacts() const { return gap_contacts_; }
  // Largest parametric overshoot |xi| or |eta| - 1 accepted by that fallback: the gap at a convex
  // edge is ~ dist tan(kink / 2) wide, dist <= reach = t/2 + release; 0.5 (a quarter of a
  // segment of size h) covers kinks up to 2 atan(h / (4 reach)) = 55 deg on the 6.25 mm shells of
  // the 2 mm panel (reach 3 mm), 68 deg on the 6.5 mm ones of the 1.6 mm plate (2.4 mm).
  static constexpr double kGapExcess = 0.5;
  void reset();

 private:
  struct SlaveState {
    int side = 0;
    double ft[3] = {0, 0, 0};
    double pen = 0.0;
  };
  std::string name_;
  NodeSet slaves_;
  std::vector<double> ks_;
  MasterSurface master_;
  ContactOptions opt_;
  std::vector<SlaveState> state_;
  std::vector<double> km_;  // per segment master stiffness
  NodeSet touched_;         // slaves + master nodes
  std::array<std::vector<double>, 3> fc_prev_, fc_now_;
  void build_grid(const Nodes& nodes, double h, double pre, double skin);

  // The stages of add_forces (contact.cpp).
  struct Hit;
  struct CycleSums;
  struct Penalty {
    double k, mstar;
  };
  void update_segments(const Nodes& nodes, double& h, double& reach);
  bool grid_stale(const Nodes& nodes, double pre) const;
  void candidates(const double x[3], const int*& first, const int*& last) const;
  Hit find_segment(const Nodes& nodes, const double xs[3], double pre) const;
  Penalty penalty(std::size_t k, int best, const double N[4], const Nodes& nodes) const;
  void respond(std::size_t k, const Nodes& nodes, const double xs[3], const Hit& hit, double dt,
               CycleSums& sums);

  // Search grid (rebuilt into these buffers when the skin is used up; see add_forces).
  std::vector<std::array<double, 6>> box_;     // per segment, current: min xyz, max xyz
  NodeSet master_nodes_;                       // nodes of the segments
  std::array<std::vector<double>, 3> grid_x_;  // their positions at the last build
  double grid_cell_ = 0.0, grid_pre_ = 0.0, grid_skin_ = 0.0;
  bool grid_valid_ = false;
  long grid_builds_ = 0, gap_contacts_ = 0;
  std::vector<char> interior_edge_;  // per segment edge (4 s + e): shared with another segment
  std::vector<std::array<long long, 6>> cells_;  // per segment: lo ijk, hi ijk of the inflated box
  long long glo_[3] = {0, 0, 0}, gn_[3] = {0, 0, 0};  // dense grid: first cell, cells per axis
  bool dense_ = true;
  std::vector<int> cell_ptr_, cell_seg_;         // dense: CSR cell -> segments (ascending)
  std::vector<std::pair<long long, int>> grid_;  // fallback: sorted (cell key, segment)
  double e_total_ = 0.0, e_fric_ = 0.0, max_pen_ = 0.0, max_pen_ratio_ = 0.0, dt0_ = 0.0,
         spring_dt_ = 1e300;
  int active_ = 0;
  std::array<double, 3> fsum_{0, 0, 0}, fnsum_{0, 0, 0}, ftsum_{0, 0, 0};
  double fn_stick_ = 0.0, fn_all_ = 0.0, slip_w_ = 0.0;
};

}  // namespace calib::fe
