#pragma once
// The finite-element line: every tension section's catenary (an FeCatenary in its own
// coordinates) with its stations one after the other in one block-tridiagonal system. Sections
// meet only through the pantographs (their supports are rigid), so the blocks between them are
// zero and one factorisation serves the whole line. Built once; immutable.
#include <memory>
#include <vector>

#include "../linalg/block_tridiag.h"
#include "fe_catenary.h"

namespace wirewave {

class FeLine {
 public:
  explicit FeLine(const SceneDesc& scene);

  /// One tension section: its catenary, where it lies, and its first station in the line's system.
  struct Section {
    std::shared_ptr<const FeCatenary> fe;
    TensionSection at;
    int first_station = 0;
  };
  const std::vector<Section>& sections() const { return sections_; }
  /// Stations of the line's system (every section's, in order), and its free unknowns.
  int stations() const { return static_cast<int>(active_.size()); }
  int dofs() const { return dofs_; }
  /// Unknowns per station block: 6 with stitch wires, else 4.
  int block() const { return sections_.front().fe->block(); }
  bool active(int station, int local) const { return active_[static_cast<std::size_t>(station)][local]; }
  /// Where each station of the line's system lies along the line [m] (each section's from its
  /// first support to its last, one section after the other).
  const std::vector<double>& station_x_m() const { return station_x_; }
  /// The section a station of the line's system belongs to.
  std::size_t section_of(int station) const;
  const BlockTridiag<kLocalDofs>& mass() const { return M_; }
  const BlockTridiag<kLocalDofs>& stiffness() const { return K_; }
  /// Every section's droppers, section by section: stations of the line's system, spans of the line.
  const std::vector<FeDropper>& droppers() const { return droppers_; }

  /// Whether section k's contact wire is within the head's reach at x (its anchor spans in the
  /// overlaps leave the pantograph's path).
  bool in_reach(std::size_t k, double x_m) const {
    return x_m >= sections_[k].at.reach_from_m && x_m <= sections_[k].at.reach_to_m;
  }
  /// The section that is the running wire at x (the split in the middle of each overlap).
  std::size_t owner_at(double x_m) const;
  /// The station of the line's system on the running wire at a station of its mesh (x_m one of
  /// its section's stations: supports, droppers).
  int running_station(double x_m) const;
  /// Section k's contact wire at x: the element (a station of the line's system) and its weights.
  WireShape contact_shape(std::size_t k, double x_m) const;
  /// Section k's static contact-wire height at x, as built [m].
  double contact_height_at(std::size_t k, double x_m) const {
    return sections_[k].fe->contact_height_at(x_m - sections_[k].at.start_m);
  }

  /// The line's own stations (build_mesh of the whole line: the stations every model and output
  /// share), each seen on its running wire: the shape there, and its static heights.
  const std::vector<double>& field_x_m() const { return field_x_; }
  const std::vector<WireShape>& field_shapes() const { return field_shapes_; }
  const std::vector<double>& field_contact_height_m() const { return field_z_; }
  const std::vector<double>& field_design_contact_height_m() const { return field_design_z_; }
  /// The other section's wires at the line's stations where two run side by side (an overlap and
  /// its anchor spans): the shape (element -1 where there is none) and its static height (NaN).
  const std::vector<WireShape>& second_shapes() const { return second_shapes_; }
  const std::vector<double>& second_contact_height_m() const { return second_z_; }

 private:
  std::vector<Section> sections_;
  std::vector<TensionSection> tension_sections_;
  std::vector<std::array<bool, kLocalDofs>> active_;
  std::vector<double> station_x_;
  int dofs_ = 0;
  BlockTridiag<kLocalDofs> M_, K_;
  std::vector<FeDropper> droppers_;
  std::vector<double> field_x_, field_z_, field_design_z_;
  std::vector<WireShape> field_shapes_, second_shapes_;
  std::vector<double> second_z_;
};

}  // namespace wirewave
