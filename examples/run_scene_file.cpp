// Load a scene file (with KEY=VALUE overrides as `--set` takes them), run it, and print each
// pantograph's statistics over the evaluation window.
//   run_scene_file SCENE.toml [KEY=VALUE ...]
#include <cstdio>

#include "wirewave/wirewave.h"  // the core library in one include

int main(int argc, char** argv) {
  using namespace wirewave;
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s SCENE.toml [KEY=VALUE ...]\n", argv[0]);
    return 2;
  }
  try {
    std::vector<Override> overrides;
    for (int i = 2; i < argc; ++i) overrides.push_back(parse_override(argv[i]));
    const SceneDesc scene = load_scene(argv[1], overrides);
    const Model model = build_model(scene);
    const Recording rec = simulate(model);
    const Metrics metrics = evaluate(model, rec).metrics;
    std::printf("%s: %s model, %.0f km/h, %.2f s simulated in %.2f s\n", scene.name.c_str(), name_of(scene.run.model),
                scene.run.speed_kmh, model.duration_s(), rec.wall_time_s);
    for (const auto& p : metrics.pantographs)
      std::printf("  %-10s Fm %.1f N  sd %.1f N  max %.1f N  min %.1f N  contact loss %.2f %%\n", p.name.c_str(),
                  p.mean_force_N, p.std_force_N, p.max_force_N, p.min_force_N, p.contact_loss_percent);
    return 0;
  } catch (const SceneError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
