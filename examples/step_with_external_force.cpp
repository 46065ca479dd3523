// Build a scene in code, step it one time step at a time, and push on the pantograph head from
// outside between steps: the hook a controller or a hardware-in-the-loop rig needs. Here a slow
// integral controller trims an extra upward force on the head so that the contact force, averaged
// over the passage of one span, follows a target. Prints the contact force now and then; exits 1
// if the mean over the scene's evaluation window misses the target by more than 5 %.
#include <cmath>
#include <cstdio>
#include <deque>

#include "wirewave/model.h"
#include "wirewave/scene.h"
#include "wirewave/step.h"

int main() {
  using namespace wirewave;
  // a simple catenary of 8 spans (EN 50318:2002-like values) and a two-mass pantograph
  SceneDesc scene;
  scene.name = "built in code";
  scene.catenary.span_count = 8;
  scene.catenary.contact_wire = {20000.0, 1.35, 195.0, 0.0};
  scene.catenary.messenger_wire = {16000.0, 1.07, 131.0, 0.0};
  scene.catenary.droppers.positions_m = {4.5, 10.25, 16.0, 21.75, 27.5, 33.25, 39.0, 44.75, 50.5, 55.5};
  PantographDesc pantograph;
  pantograph.masses_kg = {7.2, 15.0};
  pantograph.stiffnesses_N_m = {4200.0, 50.0};
  pantograph.dampings_Ns_m = {10.0, 90.0};
  scene.pantographs.push_back(pantograph);
  scene.run.model = ModelKind::Fe;
  scene.run.speed_kmh = 200.0;

  // the loader's checks and defaults (a problem would be thrown as SceneError), then the model
  const Model model = build_model(finish_scene(scene));
  State state = initial_state(model);

  // an integral controller on the head force: target mean contact force 140 N, the force averaged
  // over one span's passage (the span's own variation is not the controller's business)
  const double target_N = 140.0, gain_per_s = 3.0, dt = model.time_step_s();
  const long window = std::lround(scene.catenary.span_length_m / scene.run.speed_m_s() / dt);
  std::deque<double> recent;
  double sum = 0, extra_N = 0, window_sum = 0;
  long window_samples = 0;
  const SceneDesc& s = model.scene();
  std::printf("%8s %12s %12s %14s\n", "t [s]", "Fc [N]", "mean [N]", "extra force [N]");
  while (state.step < model.steps()) {
    state.external_force_N = {{extra_N}};  // on the head (mass 1), held over the next step
    step(model, state);
    recent.push_back(state.contact_force_N[0]);
    sum += recent.back();
    if (static_cast<long>(recent.size()) > window) {
      sum -= recent.front();
      recent.pop_front();
    }
    const double mean = sum / static_cast<double>(recent.size());
    extra_N += gain_per_s * dt * (target_N - mean);
    // the evaluation window's mean (the leading pantograph inside it)
    const double x = model.position_at_step_m(0, state.step);
    if (x >= s.analysis.window_start_m && x <= s.analysis.window_end_m) {
      window_sum += state.contact_force_N[0];
      ++window_samples;
    }
    if (state.step % 1000 == 0)
      std::printf("%8.3f %12.2f %12.2f %14.2f\n", state.time_s, state.contact_force_N[0], mean, extra_N);
  }
  const double mean = window_sum / static_cast<double>(window_samples);
  std::printf("mean contact force over the evaluation window %.0f-%.0f m: %.2f N (target %.0f N)\n",
              s.analysis.window_start_m, s.analysis.window_end_m, mean, target_N);
  return std::abs(mean - target_N) < 0.05 * target_N ? 0 : 1;
}
