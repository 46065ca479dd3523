// The finite-element line: the tension sections' catenaries, one system.
#include "fe_line.h"

#include <algorithm>
#include <cmath>

#include "wirewave/statics.h"

namespace wirewave {

FeLine::FeLine(const SceneDesc& scene) {
  // each section's catenary in its own coordinates (from its first support)
  for (const TensionSection& t : scene.catenary.tension_sections()) {
    SceneDesc own = scene;
    own.catenary = scene.catenary.section_catenary(t);
    Section sec;
    sec.fe = std::make_shared<const FeCatenary>(own);
    sec.at = t;
    sec.first_station = static_cast<int>(active_.size());
    for (int i = 0; i < static_cast<int>(sec.fe->mesh().x_m.size()); ++i) {
      std::array<bool, kLocalDofs> a{};
      for (int l = 0; l < kLocalDofs; ++l) a[l] = sec.fe->active(i, l);
      active_.push_back(a);
      station_x_.push_back(t.start_m + sec.fe->mesh().x_m[static_cast<std::size_t>(i)]);
    }
    dofs_ += sec.fe->dofs();
    sections_.push_back(std::move(sec));
    tension_sections_.push_back(t);
  }
  // the blocks, section after section (no coupling across a section's end)
  M_ = BlockTridiag<kLocalDofs>(stations());
  K_ = BlockTridiag<kLocalDofs>(stations());
  for (const Section& sec : sections_) {
    const int n = static_cast<int>(sec.fe->mesh().x_m.size()), o = sec.first_station;
    for (int i = 0; i < n; ++i) {
      M_.D[o + i] = sec.fe->mass().D[i];
      K_.D[o + i] = sec.fe->stiffness().D[i];
      if (i + 1 < n) {
        M_.U[o + i] = sec.fe->mass().U[i];
        K_.U[o + i] = sec.fe->stiffness().U[i];
      }
    }
    for (FeDropper d : sec.fe->droppers()) {
      d.section = static_cast<int>(&sec - sections_.data());
      d.station += o;
      d.span += sec.at.first_support;
      droppers_.push_back(d);
    }
  }
  // the line's stations on their running wires
  field_x_ = build_mesh(scene).x_m;
  for (double x : field_x_) {
    const std::size_t k = owner_at(x);
    field_shapes_.push_back(contact_shape(k, x));
    const double local = x - sections_[k].at.start_m;
    field_z_.push_back(sections_[k].fe->contact_height_at(local));
    field_design_z_.push_back(sections_[k].fe->design_contact_height_at(local));
    // the section beside it, between its anchors
    WireShape none;
    none.element = -1;
    double z2 = std::nan("");
    for (std::size_t j : {k + 1, k - 1})
      if (j < sections_.size()) {
        const TensionSection& t = sections_[j].at;
        const auto& xs = sections_[j].fe->mesh().x_m;
        if (x >= t.start_m + xs.front() && x <= t.start_m + xs.back()) {
          none = contact_shape(j, x);
          z2 = contact_height_at(j, x);
        }
      }
    second_shapes_.push_back(none);
    second_z_.push_back(z2);
  }
}

std::size_t FeLine::section_of(int station) const {
  std::size_t k = 0;
  while (k + 1 < sections_.size() && station >= sections_[k + 1].first_station) ++k;
  return k;
}

std::size_t FeLine::owner_at(double x_m) const { return running_section(tension_sections_, x_m); }

int FeLine::running_station(double x_m) const {
  const Section& sec = sections_[owner_at(x_m)];
  const auto& xs = sec.fe->mesh().x_m;
  const double local = x_m - sec.at.start_m;
  return sec.first_station + static_cast<int>(std::lower_bound(xs.begin(), xs.end(), local - 1e-9) - xs.begin());
}

WireShape FeLine::contact_shape(std::size_t k, double x_m) const {
  const Section& sec = sections_[k];
  WireShape w = sec.fe->contact_shape(x_m - sec.at.start_m);
  w.element += sec.first_station;
  return w;
}

}  // namespace wirewave
