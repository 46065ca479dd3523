// The linear static catenary: assembly by station into a block-tridiagonal stiffness and its
// selected inverse (the elasticity) in two sweeps. This is the "rapid method with high accuracy
// and robustness" for the static stiffness distribution that the paper's introduction asks for:
// O(n) in the number of stations, exact for the discrete model, no iteration.
#include "wirewave/statics.h"

#include "../linalg/block_tridiag.h"
#include "assembly.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace wirewave {

namespace {
constexpr int B = kLocalDofs;  // unknowns per station block

int station_of(const std::vector<double>& x, double at) {
  auto it = std::lower_bound(x.begin(), x.end(), at - 1e-9);
  return static_cast<int>(it - x.begin());
}
}  // namespace

Mesh build_mesh(const SceneDesc& s) {
  const auto& c = s.catenary;
  const bool wired = c.kind != CatenaryKind::SingleWire;
  const std::vector<double> supports = c.support_positions_m();
  const std::size_t per_span = wired ? c.droppers.positions_m.size() : 0;
  // key points: supports, droppers, stitch-wire ends
  std::vector<double> keys = supports;
  for (int j = 0; j < c.span_count; ++j)
    for (std::size_t d = 0; d < per_span; ++d) keys.push_back(supports[j] + c.dropper_position_m(j, d));
  if (c.kind == CatenaryKind::Stitched)
    for (int j = 1; j < c.span_count; ++j) {
      keys.push_back(supports[j] - c.stitch_wire.length_m / 2);
      keys.push_back(supports[j] + c.stitch_wire.length_m / 2);
    }
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end(), [](double a, double b) { return std::abs(a - b) < 1e-9; }),
             keys.end());
  // split every gap into equal elements no longer than element_length_m
  Mesh m;
  for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
    const double gap = keys[i + 1] - keys[i];
    const int n = std::max(1, static_cast<int>(std::ceil(gap / s.run.element_length_m - 1e-9)));
    for (int e = 0; e < n; ++e) m.x_m.push_back(keys[i] + gap * e / n);
  }
  m.x_m.push_back(keys.back());
  for (double xs : supports) m.support_station.push_back(station_of(m.x_m, xs));
  for (int j = 0; j < c.span_count; ++j)
    for (std::size_t d = 0; d < per_span; ++d) {
      const double p = c.dropper_position_m(j, d), half = c.stitch_wire.length_m / 2;
      m.dropper_station.push_back(station_of(m.x_m, supports[j] + p));
      const bool near_support = (p < half && j > 0) || (p > c.span_length(j) - half && j + 1 < c.span_count);
      m.dropper_on_stitch.push_back(c.kind == CatenaryKind::Stitched && near_support);
    }
  return m;
}

struct StaticCatenary::Impl {
  Mesh mesh;
  bool sections = false;  // a line of several tension sections: each section's statics alone
  std::vector<TensionSection> tension;
  std::vector<StaticCatenary> section;
  BlockTridiag<B> K;  // by station; absent or fixed unknowns are identity rows
  std::vector<std::array<bool, kLocalDofs>> active;
  std::vector<double> e;  // elasticity per station
  int dofs = 0;
};

StaticCatenary::StaticCatenary(const SceneDesc& s) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  // a line with overlaps: each section's statics alone (sections meet only through the head), the
  // line's elasticity at each station the running wire's there (FeLine's split mid-overlap)
  if (s.catenary.overlaps.any()) {
    m.sections = true;
    m.mesh = build_mesh(s);
    m.e.assign(m.mesh.x_m.size(), 0.0);
    const auto sections = s.catenary.tension_sections();
    for (std::size_t k = 0; k < sections.size(); ++k) {
      const TensionSection& t = sections[k];
      SceneDesc own = s;
      own.catenary = s.catenary.section_catenary(t);
      StaticCatenary sub(own);
      m.dofs += sub.dofs();
      for (std::size_t i = 0; i < m.mesh.x_m.size(); ++i) {
        const double x = m.mesh.x_m[i];
        if (running_section(sections, x) == k) m.e[i] = sub.elasticity_at(x - t.start_m);
      }
      m.section.push_back(std::move(sub));
    }
    m.tension = sections;
    return;
  }
  const CatenaryTopology topo = build_topology(s);
  m.active = topo.active;
  m.mesh = topo.mesh;
  const int n = static_cast<int>(m.mesh.x_m.size());

  // the shared assembly, stored by station blocks
  m.K = BlockTridiag<B>(n);
  assemble_stiffness(s, topo, StiffnessParts{}, [&m](int si, int a, int sj, int b, double v) {
    if (si == sj)
      m.K.D[si](a, b) += v;
    else
      m.K.U[si](a, b) += v;
  });
  for (int i = 0; i < n; ++i)
    for (int a = 0; a < B; ++a) {
      if (!m.active[i][a])
        m.K.D[i](a, a) = 1.0;
      else
        ++m.dofs;
    }
  if (!m.K.factor())
    throw RunError(
        "the static catenary stiffness is not positive definite (a wire without tension or an "
        "unsupported part)");
  // the elasticity at every station: the contact-wire entry of the inverse's diagonal blocks
  const auto G = m.K.inverse_diagonal();
  m.e.assign(static_cast<std::size_t>(n), 0.0);
  for (int i = 0; i < n; ++i) m.e[i] = m.active[i][CW_W] ? G[i](CW_W, CW_W) : 0.0;
}

StaticCatenary::~StaticCatenary() = default;
StaticCatenary::StaticCatenary(StaticCatenary&&) noexcept = default;
StaticCatenary& StaticCatenary::operator=(StaticCatenary&&) noexcept = default;
const Mesh& StaticCatenary::mesh() const { return impl_->mesh; }
int StaticCatenary::dofs() const { return impl_->dofs; }
const std::vector<double>& StaticCatenary::elasticity() const { return impl_->e; }

double StaticCatenary::elasticity_at(double x_m) const {
  const auto& x = impl_->mesh.x_m;
  if (x_m <= x.front() || x_m >= x.back()) return 0.0;
  auto it = std::upper_bound(x.begin(), x.end(), x_m);
  const std::size_t j = static_cast<std::size_t>(it - x.begin()), i = j - 1;
  const double t = (x_m - x[i]) / (x[j] - x[i]);
  return (1 - t) * impl_->e[i] + t * impl_->e[j];
}

std::size_t StaticCatenary::sections() const { return impl_->sections ? impl_->section.size() : 1; }

double StaticCatenary::section_elasticity_at(std::size_t k, double x_m) const {
  const Impl& m = *impl_;
  if (!m.sections) return elasticity_at(x_m);
  return m.section[k].elasticity_at(x_m - m.tension[k].start_m);
}

std::vector<double> StaticCatenary::influence_line(int station, int section) const {
  const Impl& m = *impl_;
  if (m.sections) {
    // the section's own influence line at the station (between its two stations around it when
    // the line's station is not one of its own), on every station of the line within its span
    const double x = m.mesh.x_m[static_cast<std::size_t>(station)];
    const std::size_t k = section < 0 ? running_section(m.tension, x) : static_cast<std::size_t>(section);
    const StaticCatenary& sub = m.section[k];
    const auto& sx = sub.mesh().x_m;
    const double local = x - m.tension[k].start_m;
    std::vector<double> u(m.mesh.x_m.size(), 0.0);
    if (local <= sx.front() || local >= sx.back()) return u;
    const int r = station_of(sx, local);
    std::vector<double> g = sub.influence_line(r);
    if (std::abs(sx[static_cast<std::size_t>(r)] - local) > 1e-9) {
      const std::vector<double> g0 = sub.influence_line(r - 1);
      const double a = (local - sx[static_cast<std::size_t>(r - 1)]) /
                       (sx[static_cast<std::size_t>(r)] - sx[static_cast<std::size_t>(r - 1)]);
      for (std::size_t j = 0; j < g.size(); ++j) g[j] = (1 - a) * g0[j] + a * g[j];
    }
    for (std::size_t j = 0; j < u.size(); ++j) {
      const double lj = m.mesh.x_m[j] - m.tension[k].start_m;
      if (lj < sx.front() || lj > sx.back()) continue;
      auto it = std::upper_bound(sx.begin(), sx.end(), lj);
      if (it == sx.end()) {
        u[j] = g.back();
        continue;
      }
      const std::size_t hi = static_cast<std::size_t>(it - sx.begin()), lo = hi - 1;
      const double t = (lj - sx[lo]) / (sx[hi] - sx[lo]);
      u[j] = (1 - t) * g[lo] + t * g[hi];
    }
    return u;
  }
  const int n = m.K.stations();
  std::vector<double> x(static_cast<std::size_t>(n * B), 0.0);
  if (m.active[station][CW_W]) x[static_cast<std::size_t>(station * B + CW_W)] = 1.0;
  m.K.solve(x.data());
  std::vector<double> u(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) u[i] = m.active[i][CW_W] ? x[static_cast<std::size_t>(i * B + CW_W)] : 0.0;
  return u;
}

std::vector<double> StaticCatenary::dense_stiffness(int* n_out) const {
  const Impl& m = *impl_;
  if (m.sections) throw std::logic_error("dense_stiffness: a line of several tension sections has one per section");
  const int n = m.K.stations(), N = n * B;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(N, N);
  for (int i = 0; i < n; ++i) {
    K.block<B, B>(i * B, i * B) = m.K.D[i];
    if (i + 1 < n) {
      K.block<B, B>(i * B, (i + 1) * B) = m.K.U[i];
      K.block<B, B>((i + 1) * B, i * B) = m.K.U[i].transpose();
    }
  }
  *n_out = N;
  return {K.data(), K.data() + static_cast<std::size_t>(N) * N};
}

}  // namespace wirewave
