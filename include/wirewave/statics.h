#pragma once
// Linear static model of the whole catenary: every wire a tensioned Euler-Bernoulli beam,
// droppers taut springs, steady arms and messenger supports springs, both wires anchored at the
// first and last support. Its compliance along the contact wire is the elasticity e(x).
#include <memory>
#include <vector>

#include "wirewave/scene.h"

namespace wirewave {

/// The mesh stations shared by all wires: sorted positions along the line.
struct Mesh {
  std::vector<double> x_m;              ///< station positions [m], first 0, last the line length
  std::vector<int> support_station;     ///< station index of every support (span_count + 1)
  std::vector<int> dropper_station;     ///< station index of every dropper, line order
  std::vector<bool> dropper_on_stitch;  ///< dropper hangs from a stitch wire (else the messenger)
};

/// Stations: supports, droppers and stitch-wire ends are nodes, gaps split into elements of at
/// most `element_length_m`.
Mesh build_mesh(const SceneDesc& scene);

/// The assembled static stiffness, factored once (block-tridiagonal by station).
class StaticCatenary {
 public:
  explicit StaticCatenary(const SceneDesc& scene);
  ~StaticCatenary();
  StaticCatenary(StaticCatenary&&) noexcept;
  StaticCatenary& operator=(StaticCatenary&&) noexcept;

  const Mesh& mesh() const;
  /// Number of free unknowns (displacements and rotations not fixed by the anchors).
  int dofs() const;

  /// Elasticity e at every station: contact-wire uplift per unit upward force there [m/N],
  /// the diagonal of the inverse stiffness, for all stations in one sweep. On a line of several
  /// tension sections: its running wire's at each station (each section alone: they meet only
  /// through the head; in the middle span of an overlap a head lifting both wires meets both).
  const std::vector<double>& elasticity() const;

  /// e(x) by linear interpolation between stations [m/N] (0 outside the line).
  double elasticity_at(double x_m) const;

  /// Contact-wire uplift at every station under a unit upward force at station `s` [m/N]
  /// (one block solve; by symmetry also the uplift at s for a unit force at each station). On a
  /// line of several tension sections: of section `section`'s contact wire (-1: the running wire's
  /// at the station), under the force on that wire, at every station within its span (0 beyond).
  std::vector<double> influence_line(int station, int section = -1) const;

  /// The tension sections' count (1 without overlaps), and section k's contact-wire elasticity at
  /// x along the line, that section alone [m/N] (0 outside its span).
  std::size_t sections() const;
  double section_elasticity_at(std::size_t k, double x_m) const;

  /// The full stiffness matrix, dense, for tests on small scenes (6 unknowns per station).
  std::vector<double> dense_stiffness(int* n_out) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace wirewave
