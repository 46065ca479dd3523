// wirewave render SCENE -o DIR [--view V] [--fps N] [--width W --height H] [--format F]: frames
// of the run at t_k = k / fps (frame_00000.png ...), or an MP4 through ffmpeg, or a GIF preview.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "common.h"
#include "subcommands.h"
#include "wirewave/error.h"
#include "wirewave/output.h"
#include "wirewave/png.h"
#include "wirewave/render.h"
#include "wirewave/simulate.h"

namespace wirewave::cli {

namespace {
struct RenderArgs : SceneArgs {
  std::string out_dir, view = "follow", format = "png", from_dir;
  double fps = 0;
  int width = 0, height = 0;
};

int render(const RenderArgs& a) {
  const std::vector<std::string> inputs = {scene_path_of(a), a.from_dir};
  check_output_dir(a.out_dir, inputs);  // refused before the run, not after it
  SceneDesc scene = load(a);
  View view;
  try {
    view = parse_view(a.view);
  } catch (const std::invalid_argument& e) {
    throw scene_error({"--view", 0, 0}, "--view", e.what());
  }
  if (a.format != "png" && a.format != "mp4" && a.format != "gif")
    throw scene_error({"--format", 0, 0}, "--format", "'" + a.format + "' is not allowed (one of png, mp4, gif)");
  const double fps = a.fps > 0 ? a.fps : scene.render.fps;
  RenderOptions o = render_options(scene, view);
  if (a.width > 0) o.width_px = a.width;
  if (a.height > 0) o.height_px = a.height;
  if (a.format != "png" && (o.width_px % 2 || o.height_px % 2))
    throw scene_error({"--width", 0, 0}, "--width/--height", "H.264 needs an even width and height");
  if (a.format != "png") require_ffmpeg("--format " + a.format);  // before the run, not after

  // the run, keeping the wire field around every frame time, or a simulate --frames folder
  Model model;
  Recording rec;
  if (!a.from_dir.empty()) {
    CompletedRun run = reuse_run(a, a.from_dir);
    model = std::move(run.model);
    rec = std::move(run.rec);
    if (!has_frame_fields(model, rec, fps))
      throw scene_error({a.from_dir + "/frames.bin", 0, 0}, "--from",
                        "the folder keeps no wire field at " + std::to_string(static_cast<int>(fps)) +
                            " fps (simulate it with --frames and the same render.fps, or drop --from)");
  } else {
    model = build_model(scene, budget_of(a));
    tell_before_run(a, model);
    Progress bar(a.quiet, "simulate");
    rec = simulate(model, [&](double f) { bar(f); }, frame_field_steps(model, fps));
  }
  const auto frames = frame_states(model, rec, fps);
  const LineGeometry line = line_geometry(model, rec.field_x_m);

  // draw every frame, write PNGs or feed the video
  const auto start = std::chrono::steady_clock::now();
  write_dir_atomically(a.out_dir, [&](const std::string& dir) {
    FrameRenderer renderer(o.width_px, o.height_px);
    std::unique_ptr<VideoWriter> video;
    const std::string mp4 = dir + "/" + (a.format == "gif" ? "video.tmp.mp4" : "video.mp4");
    if (a.format != "png") video = std::make_unique<VideoWriter>(mp4, o.width_px, o.height_px, fps);
    Progress bar(a.quiet, "render");
    for (std::size_t k = 0; k < frames.size(); ++k) {
      const auto& px = renderer.render(build_draw_list(line, frames[k], o));
      if (video) {
        video->add(px);
        if (k == 0) write_png(dir + "/poster.png", px.data(), o.width_px, o.height_px, o.width_px * 4);
      } else {
        char name[32];
        std::snprintf(name, sizeof name, "/frame_%05zu.png", k);
        write_png(dir + name, px.data(), o.width_px, o.height_px, o.width_px * 4);
      }
      bar(static_cast<double>(k + 1) / static_cast<double>(frames.size()));
    }
    if (video) video->close();
    if (a.format == "gif") {
      gif_from_video(mp4, dir + "/preview.gif", std::min(o.width_px, 480), std::min(fps, 15.0));
      std::filesystem::remove(mp4);
    }
  }, inputs);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!a.quiet)
    std::printf("%zu frames (%s view, %d x %d, %.6g fps, t = k / fps up to %.3f s) in %.2f s (%.1f frames/s; simulation "
                "%.2f s%s); wrote %s\n",
                frames.size(), view_name(view), o.width_px, o.height_px, fps, frames.back().time_s, wall,
                static_cast<double>(frames.size()) / wall, rec.wall_time_s, a.from_dir.empty() ? "" : ", reused",
                a.out_dir.c_str());
  return 0;
}
}  // namespace

void register_render(CLI::App& app, std::function<int()>& run) {
  auto args = std::make_shared<RenderArgs>();
  auto* sub = app.add_subcommand("render", "draw the run's frames off-screen (OSMesa): PNG frames, MP4 or GIF");
  add_scene_args(sub, *args);
  sub->add_option("-o,--output", args->out_dir, "output folder")->required();
  sub->add_option("--view", args->view, "follow (default), overview or perspective");
  sub->add_option("--fps", args->fps, "frames per second (default render.fps of the scene)");
  sub->add_option("--width", args->width, "frame width in pixels (default render.width_px)");
  sub->add_option("--height", args->height, "frame height in pixels (default render.height_px)");
  sub->add_option("--format", args->format, "png (numbered frames, default), mp4 (H.264 via ffmpeg) or gif (preview)");
  sub->add_option("--from", args->from_dir,
                  "draw a `simulate --frames` folder of the same scene instead of running it again");
  sub->callback([&run, args] { run = [args] { return guarded([&] { return render(*args); }); }; });
}

}  // namespace wirewave::cli
