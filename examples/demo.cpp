// The README's main job: renders the built-in default scene (or reads a real frame of any size, or a
// colour image alone), runs the detection pipelines on the chosen backend, prints the detections and
// the per-stage timings, and writes detections.json (docs/detections.schema.json) and debug.png.
// `parvis_demo --help` lists the options; docs/your-own-camera.md walks through a real frame.
#include <cstdio>
#include <fstream>
#include <optional>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "cli/command_line.hpp"
#include "demo/detections_json.hpp"
#include "demo/real_frame.hpp"
#include "eval/colour_lut.hpp"
#include "eval/scene_lut.hpp"
#include "parvis/colour_debug_view.hpp"
#include "parvis/colour_detector.hpp"
#include "parvis/debug_view.hpp"
#include "parvis/error.hpp"
#include "parvis/opencv.hpp"
#include "parvis/perception.hpp"
#include "parvis/pose.hpp"
#include "parvis/sim/renderer.hpp"

namespace {

using parvis_demo::fail;

struct Arguments {
  std::string backend = "auto", out = ".", config, scene, depth, colour, lut, pose, image;
  parvis_demo::CameraOptions camera;
};

parvis_cli::CommandLine command_line(Arguments& a) {
  parvis_cli::CommandLine cli(
      "parvis_demo", "[--scene scene.yaml | --depth D --colour C (--camera P | --intrinsics K) | --image I] [options]",
      "Runs parvis's detection pipelines on one frame: the built-in simulated scene (default), a scene file, a\n"
      "real RGB-D frame of any size, or (--image) a colour image alone through the colour-camera pipeline.\n"
      "Prints the detections and per-stage timings; writes detections.json and debug.png into --out.");
  cli.value("--backend", "SPEC", a.backend, "auto | cpu | cpu:N | opencl | opencl:gpu | opencl:N (default auto)");
  cli.value("--out", "DIR", a.out, "existing folder for detections.json and debug.png (default .)");
  cli.value("--config", "FILE", a.config, "pipeline YAML (PerceptionConfig; with --image: ColourDetectorConfig)");
  cli.value("--scene", "FILE", a.scene, "simulator scene YAML instead of the built-in scene");
  cli.value("--depth", "FILE", a.depth, "real frame: depth image, 16-bit PNG in mm or 32-bit float EXR/TIFF");
  cli.value("--colour", "FILE", a.colour, "real frame: colour image (read as BGR)");
  cli.value("--camera", "PATH", a.camera.camera,
            "real frame: Kinect v2 parameter file (512x424 + 1920x1080 only)\nor an iai_kinect2 calibration folder "
            "(at the images' sizes)");
  cli.value("--intrinsics", "K", a.camera.intrinsics,
            "real frame: depth pinhole intrinsics, fx,fy,cx,cy or a file with a 3x3 K;\nalone, colour is registered "
            "to depth (SUN RGB-D, RealSense aligned)");
  cli.value("--colour-intrinsics", "K", a.camera.colour_intrinsics, "colour intrinsics when not registered to depth");
  cli.value("--extrinsic", "R,t", a.camera.extrinsic,
            "colour <- depth: 9 rotation values row-major, then t in mm\n(default identity)");
  cli.value("--pose", "x,y,h,yaw,pitch,roll", a.pose,
            "real frame: robot <- camera, mm and radians (positive pitch looks down)");
  cli.value("--lut", "FILE", a.lut, "colour table (.lut), e.g. made by parvis_lut");
  cli.value("--image", "FILE", a.image, "colour-camera pipeline on one image, no depth");
  return cli;
}

// Mistakes in the combination of options, before anything runs.
void check_combination(const Arguments& a) {
  if (!parvis_demo::is_directory(a.out)) fail("--out: " + a.out + " is not an existing folder");
  const bool real = !a.depth.empty(), image = !a.image.empty();
  const bool camera_given = !a.camera.camera.empty() || !a.camera.intrinsics.empty() ||
                            !a.camera.colour_intrinsics.empty() || !a.camera.extrinsic.empty();
  if (image && (real || !a.colour.empty() || camera_given || !a.pose.empty() || !a.scene.empty()))
    fail(
        "--image runs the colour pipeline alone: it takes no --depth, --colour, --camera, --intrinsics, --pose or "
        "--scene");
  if (!real && (!a.colour.empty() || camera_given || !a.pose.empty()) && !image)
    fail(
        "--colour, --camera, --intrinsics, --extrinsic and --pose describe a real frame: give --depth too (the "
        "built-in scene has its own camera and pose)");
  if (real && !a.scene.empty()) fail("--scene and --depth exclude each other");
  if (real && a.colour.empty()) fail("--depth needs --colour");
}

void print_stages(const std::vector<parvis::StageTiming>& stages) {
  double total = 0;
  for (const auto& s : stages) {
    std::printf("stage %-22s %7.3f ms\n", s.stage.c_str(), s.milliseconds);
    total += s.milliseconds;
  }
  std::printf("stages total %.3f ms\n", total);
}

void write_outputs(const std::string& out, const nlohmann::json& json, const cv::Mat& picture) {
  const std::string json_path = out + "/detections.json", png_path = out + "/debug.png";
  std::ofstream file(json_path);
  file << json.dump(2) << "\n";
  if (!file.good()) fail("cannot write " + json_path);
  if (!cv::imwrite(png_path, picture)) fail("cannot write " + png_path);
  std::printf("wrote %s and %s\n", json_path.c_str(), png_path.c_str());
}

// The colour-camera pipeline on one image file.
int colour_only(const parvis::Executor& ex, const Arguments& args, const parvis_cli::CommandLine& cli) {
  const cv::Mat frame = cv::imread(args.image, cv::IMREAD_COLOR);
  if (frame.empty()) fail("cannot read " + args.image);
  if (args.lut.empty())
    cli.note_default("the built-in HSV table for a green carpet and an orange ball (--lut); train one for your hall");
  if (args.config.empty()) cli.note_default("the default colour pipeline configuration (--config)");
  const parvis::Lut lut = args.lut.empty() ? parvis_examples::default_colour_lut() : parvis::Lut::load(args.lut);
  const parvis::ColourDetectorConfig config =
      args.config.empty() ? parvis::ColourDetectorConfig{} : parvis::ColourDetectorConfig::load(args.config);
  parvis::ColourDetector detector(ex, frame.cols, frame.rows, lut, parvis::ColourCamera{}, config);
  std::printf("input: %s (%dx%d), %s scorers\n", args.image.c_str(), frame.cols, frame.rows,
              config.ball.model.empty() ? "rule" : "learned");
  detector.detect(parvis::host_view(frame));  // first frame pays first touches
  const parvis::ColourDetections d = detector.detect(parvis::host_view(frame));
  for (const auto& b : d.balls)
    if (b.accepted)
      std::printf("ball      pixel (%6.1f, %6.1f)  box %dx%d  %lld px  score %.2f\n", b.x + 0.5f, b.y + 0.5f,
                  b.box.x1 - b.box.x0, b.box.y1 - b.box.y0, static_cast<long long>(b.pixels), b.score);
  for (const auto& o : d.obstacles)
    if (o.candidate.accepted)
      std::printf("obstacle  %-13s box (%d, %d)-(%d, %d)  score %.2f\n",
                  o.kind == parvis::ColourObstacleKind::boundary_dent ? "boundary dent" : "dark region",
                  o.candidate.box.x0, o.candidate.box.y0, o.candidate.box.x1, o.candidate.box.y1, o.candidate.score);
  std::printf("%zu ball candidates, %d accepted; %zu obstacle candidates, %d accepted\n", d.balls.size(),
              d.accepted_balls, d.obstacles.size(), d.accepted_obstacles);
  print_stages(d.stages);
  const parvis_demo::FrameInfo info{"colour_image", args.image, 0, 0, frame.cols, frame.rows};
  write_outputs(args.out, parvis_demo::to_json(ex, info, d, detector.boundary()),
                parvis::colour_debug_picture(frame, detector, d));
  return 0;
}

// Warns when the result itself shows a wrong pose: the floor seen as one obstacle, wide in both
// directions (robots are under 1 m, walls thin) and holding a fifth of the frame's pixels.
void check_result(const parvis::Detections& d, const cv::Mat& depth) {
  const double pixels = static_cast<double>(depth.total());
  for (const auto& o : d.obstacles)
    if (static_cast<double>(o.points) > 0.2 * pixels && o.extent.minCoeff() >= 1500)
      std::fprintf(stderr,
                   "warning: one obstacle %.0f x %.0f mm holds %lld points, %.0f %% of the depth pixels: the floor is "
                   "probably seen as an obstacle; check --pose (the roll's sign, the height in mm, the pitch)\n",
                   o.extent.x(), o.extent.y(), static_cast<long long>(o.points),
                   100.0 * static_cast<double>(o.points) / pixels);
}

int rgbd(const parvis::Executor& ex, const Arguments& args, const parvis_cli::CommandLine& cli) {
  parvis::PerceptionConfig config =
      args.config.empty() ? parvis::PerceptionConfig{} : parvis::PerceptionConfig::load(args.config);
  if (args.config.empty()) cli.note_default("the default pipeline configuration (--config)");
  cv::Mat depth, colour;
  std::optional<parvis::CameraModel> model;
  Eigen::Isometry3f pose;
  std::optional<Eigen::Isometry3f> field_from_robot;  // known in simulation; a robot's localisation gives it
  parvis_demo::FrameInfo info;
  if (!args.depth.empty()) {
    depth = cv::imread(args.depth, cv::IMREAD_UNCHANGED);
    if (depth.empty()) fail("--depth: cannot read " + args.depth);
    colour = cv::imread(args.colour, cv::IMREAD_COLOR);
    if (colour.empty()) fail("--colour: cannot read " + args.colour);
    if (depth.type() != CV_16UC1 && depth.type() != CV_32FC1)
      fail("--depth: " + args.depth + " must be one channel of 16-bit (mm) or 32-bit float (mm)");
    model.emplace(parvis_demo::load_camera(args.camera, depth.size(), colour.size()));
    if (args.pose.empty()) {
      cli.note_default("--pose 0,0,700,0,0.26,0: the camera 700 mm above the floor, 15 degrees down");
      pose = parvis::robot_from_camera(0, 0, 700, 0, 0.26f, 0);
    } else {
      pose = parvis_demo::parse_pose(args.pose);
    }
    for (const auto& w : parvis::camera_pose_warnings(pose)) std::fprintf(stderr, "warning: --pose: %s\n", w.c_str());
    if (args.lut.empty())
      cli.note_default(
          "the simulator's colour table (--lut): it is made for the built-in scene, so real walls and "
          "shirts may take field or line classes; build one with parvis_lut");
    info = {"rgbd_frame", args.depth + " + " + args.colour, depth.cols, depth.rows, colour.cols, colour.rows};
    std::printf("input: %s (%dx%d) + %s (%dx%d)\n", args.depth.c_str(), depth.cols, depth.rows, args.colour.c_str(),
                colour.cols, colour.rows);
  } else {
    const parvis::sim::Scene scene =
        args.scene.empty() ? parvis::sim::default_scene() : parvis::sim::Scene::load(args.scene);
    const parvis::sim::Renderer renderer;
    const parvis::sim::Frame frame = renderer.render(scene, 0);
    depth = frame.depth;
    colour = frame.colour;
    model.emplace(parvis::sim::camera_model(renderer.rig()));
    pose = frame.robot_from_depth;
    field_from_robot = frame.field_from_robot;
    info = {args.scene.empty() ? "rgbd_scene" : "rgbd_scene_file",
            args.scene.empty() ? "built-in" : args.scene,
            depth.cols,
            depth.rows,
            colour.cols,
            colour.rows};
    std::printf("input: %s scene, %zu objects\n", args.scene.empty() ? "built-in default" : args.scene.c_str(),
                scene.objects.size());
    for (const auto& o : frame.objects)
      std::printf("  truth %-14s %-7s robot frame (%6.0f, %6.0f, %5.0f) mm\n", o.name.c_str(),
                  parvis::sim::to_string(o.type), o.centre_robot.x(), o.centre_robot.y(), o.centre_robot.z());
  }
  const parvis::Lut lut = args.lut.empty() ? parvis_examples::scene_lut() : parvis::Lut::load(args.lut);
  // OpenCV reads images as BGR whatever the configuration says.
  if (!args.config.empty() && config.registration.colour_format != parvis::PixelFormat::bgr8)
    std::printf("parvis_demo: registration.colour_format %s of %s replaced by bgr8: OpenCV reads images as BGR\n",
                parvis::to_string(config.registration.colour_format), args.config.c_str());
  config.registration.colour_format = parvis::PixelFormat::bgr8;
  parvis::Perception perception(ex, *model, lut, pose, config);
  if (field_from_robot) perception.set_field_pose(*field_from_robot);
  ex.warm_up();
  perception.process(parvis::host_view(depth), parvis::host_view(colour));  // first frame pays first touches
  const parvis::Detections detections = perception.process(parvis::host_view(depth), parvis::host_view(colour));

  for (const auto& b : detections.balls)
    std::printf("ball      robot frame (%6.0f, %6.0f, %5.0f) mm  %s%s %lld px  score %.2f\n", b.robot.x(), b.robot.y(),
                b.robot.z(), b.in_air ? "in the air" : "on the ground", b.above_camera ? ", above the camera" : "",
                static_cast<long long>(b.pixels), b.score);
  for (const auto& o : detections.obstacles)
    std::printf("obstacle  robot frame (%6.0f, %6.0f) mm  %-13s extent %4.0f x %4.0f mm  %lld points\n", o.position.x(),
                o.position.y(), parvis::to_string(o.kind), o.extent.x(), o.extent.y(),
                static_cast<long long>(o.points));
  print_stages(detections.stages);
  check_result(detections, depth);
  write_outputs(args.out, parvis_demo::to_json(ex, info, detections), parvis::debug_panel(perception, detections));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Arguments args;
  parvis_cli::CommandLine cli = command_line(args);
  if (const auto exit_code = cli.parse(argc, argv)) return *exit_code;
  return parvis_cli::exit_code_of([&] {
    check_combination(args);
    if (!cli.given("--backend")) cli.note_default("--backend auto (an OpenCL GPU when there is one, else the CPU)");
    const parvis::Executor ex(args.backend);
    std::printf("backend: %s\n", ex.description().c_str());
    return args.image.empty() ? rgbd(ex, args, cli) : colour_only(ex, args, cli);
  });
}
