#pragma once
// `parvis_lut build`: every source of a request added to one table (docs/tools/parvis_lut.md).
// Classes are taken by name, in the order of the sources: --hsv, --yuv, --bitbots, --bitbots-yaml,
// --yolo classes, --mask; a class named by several sources gets the union of their cells. The
// sample sources (--yolo, --mask) share one LutTrainer, so that purity weighs all their pixels.
#include <algorithm>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "lut_tool/bitbots_yaml.hpp"
#include "lut_tool/boxes.hpp"
#include "lut_tool/images.hpp"
#include "lut_tool/yolo.hpp"
#include "parvis/lut.hpp"
#include "parvis/lut_trainer.hpp"
#include "parvis/opencv.hpp"

namespace parvis_lut {

// "class=path", and for --mask "class=image:mask" (split at the last ':').
struct ClassSource {
  std::string name, path, mask;
};

inline ClassSource parse_class_source(const std::string& option, const std::string& text, bool with_mask) {
  const std::string shape = with_mask ? "CLASS=image.png:mask.png" : "CLASS=file";
  const std::size_t equals = text.find('=');
  if (equals == std::string::npos || equals == 0 || equals + 1 == text.size())
    parvis::detail::throw_error(option + ": expected " + shape + ", got '" + text + "'");
  ClassSource s{text.substr(0, equals), text.substr(equals + 1), ""};
  if (with_mask) {
    const std::size_t colon = s.path.rfind(':');
    if (colon == std::string::npos || colon == 0 || colon + 1 == s.path.size())
      parvis::detail::throw_error(option + ": expected " + shape + ", got '" + text + "'");
    s.mask = s.path.substr(colon + 1);
    s.path = s.path.substr(0, colon);
  }
  return s;
}

struct BuildRequest {
  parvis::ChannelOrder order = parvis::ChannelOrder::bgr;
  parvis::LutBits bits{};
  std::vector<std::string> hsv, yuv, yolo;
  std::vector<ClassSource> bitbots, bitbots_yaml, masks;
  std::vector<std::string> yolo_classes;  // the label classes to learn
  std::vector<std::string> names;         // obj.names; empty: label id k is yolo_classes[k]
  bool background_outside = true;
  parvis::SampleOptions samples{};
};

struct BuildResult {
  parvis::Lut lut;
  std::vector<double> pixels;  // per class of lut: labelled pixels it was built from, -1 when it had none
  std::vector<std::string> notes;
};

namespace detail {

// Class names in table order, each with the source that first named it, so that a 9th is named.
class ClassPlan {
 public:
  void add(const std::string& name, const std::string& source) {
    if (std::find(names_.begin(), names_.end(), name) != names_.end()) return;
    if (names_.size() == static_cast<std::size_t>(parvis::Lut::max_classes)) {
      std::string list;
      for (const auto& n : names_) list += (list.empty() ? "" : ", ") + n;
      parvis::detail::throw_error("class '" + name + "' (from " + source +
                                  ") would be a 9th class; a table holds at most 8 (" + list + ")");
    }
    if (name.empty() || name.size() > 64)
      parvis::detail::throw_error(source + ": class name '" + name + "' must be 1 to 64 bytes long");
    names_.push_back(name);
  }
  const std::vector<std::string>& names() const { return names_; }

 private:
  std::vector<std::string> names_;
};

inline void add_cells(parvis::Lut& lut, const std::string& name, std::vector<std::uint32_t> cells) {
  const auto mask = static_cast<std::uint8_t>(1u << lut.class_index(name));
  for (std::uint32_t i = 0; i < lut.cells(); ++i)
    if (lut.data()[i] & mask) cells.push_back(i);
  lut.set_class_cells(name, cells);
}

inline std::vector<std::uint32_t> cells_of(const parvis::Lut& lut, int bit) {
  std::vector<std::uint32_t> cells;
  const auto mask = static_cast<std::uint8_t>(1u << bit);
  for (std::uint32_t i = 0; i < lut.cells(); ++i)
    if (lut.data()[i] & mask) cells.push_back(i);
  return cells;
}

inline parvis::PixelFormat format_of(parvis::ChannelOrder order) {
  return order == parvis::ChannelOrder::rgb ? parvis::PixelFormat::rgb8 : parvis::PixelFormat::bgr8;
}

// The YOLO images into the trainer: per class the pixels inside its boxes, and (background
// outside) the pixels outside every box of any class as background.
inline void add_yolo(const BuildRequest& r, parvis::LutTrainer& trainer, std::vector<std::string>& notes) {
  const auto& classes = trainer.class_names();
  std::map<std::string, std::int64_t> boxes_of;
  std::int64_t images = 0;
  for (const std::string& list : r.yolo) {
    for (const std::string& image_path : read_image_list(list)) {
      const cv::Mat image = read_colour(image_path, r.order, "--yolo " + list);
      const std::string labels = label_path(image_path);
      const std::vector<YoloBox> boxes = parse_yolo_labels(read_text_file(labels, "--yolo " + list), labels);
      std::vector<cv::Mat> masks(classes.size());
      cv::Mat background;
      if (r.background_outside) background = cv::Mat(image.size(), CV_8UC1, cv::Scalar(255));
      for (const YoloBox& b : boxes) {
        std::string name;
        if (!r.names.empty()) {
          if (static_cast<std::size_t>(b.id) >= r.names.size())
            parvis::detail::throw_error(labels + ": class id " + std::to_string(b.id) + " but --names lists " +
                                        std::to_string(r.names.size()) + " classes");
          name = r.names[static_cast<std::size_t>(b.id)];
        } else if (static_cast<std::size_t>(b.id) < r.yolo_classes.size()) {
          name = r.yolo_classes[static_cast<std::size_t>(b.id)];
        }
        const PixelRect p = pixel_rect(b, image.cols, image.rows);
        if (p.x1 <= p.x0 || p.y1 <= p.y0) continue;
        const cv::Rect rect(p.x0, p.y0, p.x1 - p.x0, p.y1 - p.y0);
        if (!background.empty()) background(rect).setTo(0);
        if (std::find(r.yolo_classes.begin(), r.yolo_classes.end(), name) == r.yolo_classes.end()) continue;
        const auto k = static_cast<std::size_t>(std::find(classes.begin(), classes.end(), name) - classes.begin());
        if (masks[k].empty()) masks[k] = cv::Mat::zeros(image.size(), CV_8UC1);
        masks[k](rect).setTo(255);
        ++boxes_of[name];
      }
      std::vector<parvis::ConstHostView> views(classes.size());
      for (std::size_t k = 0; k < classes.size(); ++k)
        if (!masks[k].empty()) views[k] = parvis::host_view(masks[k]);
      trainer.add(parvis::host_view(image, format_of(r.order)), views,
                  background.empty() ? parvis::ConstHostView{} : parvis::host_view(background));
      ++images;
    }
  }
  std::string line = "yolo: " + std::to_string(images) + " images;";
  for (const auto& name : r.yolo_classes) line += " " + name + " " + std::to_string(boxes_of[name]) + " boxes";
  notes.push_back(line);
}

inline void add_masks(const BuildRequest& r, parvis::LutTrainer& trainer) {
  const auto& classes = trainer.class_names();
  for (const ClassSource& s : r.masks) {
    const cv::Mat image = read_colour(s.path, r.order, "--mask " + s.name);
    const cv::Mat mask = read_mask(s.mask, "--mask " + s.name);
    if (mask.size() != image.size())
      parvis::detail::throw_error("--mask " + s.name + ": mask '" + s.mask + "' is " + std::to_string(mask.cols) + "x" +
                                  std::to_string(mask.rows) + " but image '" + s.path + "' is " +
                                  std::to_string(image.cols) + "x" + std::to_string(image.rows));
    std::vector<parvis::ConstHostView> views(classes.size());
    views[static_cast<std::size_t>(std::find(classes.begin(), classes.end(), s.name) - classes.begin())] =
        parvis::host_view(mask);
    trainer.add(parvis::host_view(image, format_of(r.order)), views);
  }
}

}  // namespace detail

inline BuildResult build_table(const BuildRequest& r) {
  // Every text source is read, and every class named, before the first table cell is touched.
  std::vector<std::pair<std::string, std::vector<BoxClass>>> hsv, yuv;
  for (const auto& path : r.hsv) hsv.emplace_back(path, read_boxes(path, BoxSpace::hsv));
  for (const auto& path : r.yuv) yuv.emplace_back(path, read_boxes(path, BoxSpace::yuv));
  std::vector<std::vector<Rgb>> colour_sets;
  for (const auto& s : r.bitbots_yaml) colour_sets.push_back(read_bitbots_colours(s.path));
  if (!r.yolo.empty() && r.yolo_classes.empty())
    parvis::detail::throw_error("--yolo needs --classes (or --names to learn every class it lists)");
  for (const auto& name : r.yolo_classes)
    if (!r.names.empty() && std::find(r.names.begin(), r.names.end(), name) == r.names.end())
      parvis::detail::throw_error("--classes: '" + name + "' is not in --names");

  detail::ClassPlan plan;
  for (const auto& [path, classes] : hsv)
    for (const auto& c : classes) plan.add(c.name, "--hsv " + path);
  for (const auto& [path, classes] : yuv)
    for (const auto& c : classes) plan.add(c.name, "--yuv " + path);
  for (const auto& s : r.bitbots) plan.add(s.name, "--bitbots");
  for (const auto& s : r.bitbots_yaml) plan.add(s.name, "--bitbots-yaml");
  std::vector<std::string> sample_classes;
  auto add_sample_class = [&](const std::string& name, const std::string& source) {
    plan.add(name, source);
    if (std::find(sample_classes.begin(), sample_classes.end(), name) == sample_classes.end())
      sample_classes.push_back(name);
  };
  if (!r.yolo.empty())
    for (const auto& name : r.yolo_classes) add_sample_class(name, "--classes");
  for (const auto& s : r.masks) add_sample_class(s.name, "--mask");
  if (plan.names().empty()) parvis::detail::throw_error("build: no sources (see --help)");

  BuildResult result{parvis::Lut(r.order, r.bits), {}, {}};
  parvis::Lut& lut = result.lut;
  for (const auto& name : plan.names()) lut.add_class(name);
  for (const auto& entry : hsv)
    for (const auto& c : entry.second) lut.add_hsv_class(c.name, hsv_boxes(c));
  for (const auto& entry : yuv)
    for (const auto& c : entry.second) lut.add_yuv_class(c.name, yuv_boxes(c));
  for (const auto& s : r.bitbots) {
    const cv::Mat planes = read_bitbots_planes(s.path);
    const parvis::Lut converted = parvis::lut_from_bitbots({{s.name, parvis::host_view(planes)}}, r.order, r.bits);
    detail::add_cells(lut, s.name, detail::cells_of(converted, 0));
  }
  for (std::size_t i = 0; i < r.bitbots_yaml.size(); ++i) {
    std::vector<std::uint32_t> cells;
    for (const Rgb& c : colour_sets[i])
      cells.push_back(r.order == parvis::ChannelOrder::rgb ? lut.index(c[0], c[1], c[2]) : lut.index(c[2], c[1], c[0]));
    detail::add_cells(lut, r.bitbots_yaml[i].name, std::move(cells));
  }

  result.pixels.assign(plan.names().size(), -1.0);
  if (!sample_classes.empty()) {
    parvis::LutTrainer trainer(r.order, r.bits, sample_classes);
    if (!r.yolo.empty()) detail::add_yolo(r, trainer, result.notes);
    detail::add_masks(r, trainer);
    const parvis::Lut trained = trainer.build(r.samples);
    for (std::size_t k = 0; k < sample_classes.size(); ++k) {
      detail::add_cells(lut, sample_classes[k], detail::cells_of(trained, static_cast<int>(k)));
      double pixels = 0;
      for (double n : trainer.counts(static_cast<int>(k))) pixels += n;
      result.pixels[static_cast<std::size_t>(lut.class_index(sample_classes[k]))] = pixels;
    }
  }
  return result;
}

}  // namespace parvis_lut
