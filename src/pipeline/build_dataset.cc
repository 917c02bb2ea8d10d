#include "roughlabel/pipeline/build_dataset.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "roughlabel/core/version.h"
#include "roughlabel/dataset/frames_csv.h"
#include "roughlabel/evaluation/confusion.h"
#include "roughlabel/io/files.h"

namespace roughlabel::pipeline {
namespace fs = std::filesystem;

namespace {

using dataset::Split;

struct Frame {
  int session = 0;  // position in DatasetOptions::labels_dirs
  int64_t index = 0;
  std::string name;  // output file stem: NNNNNN, or s<session>_NNNNNN with several sessions
  double speed_mps = 0.0;
  std::string image_path;
  std::string label_path;
  int64_t labeled_pixels = 0;
  dataset::ClassFrequencies frequencies;
  Split split = Split::kTrain;
  int bracket = -1;
};

constexpr Split kSplits[3] = {Split::kTrain, Split::kVal, Split::kTest};

std::string FrameName(int64_t index) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%06lld", static_cast<long long>(index));
  return buf;
}

std::string Absolute(const std::string& path) {
  return fs::absolute(fs::path(path)).lexically_normal().string();
}

bool IsDirectory(const std::string& path) {
  std::error_code ec;
  return fs::is_directory(path, ec);
}

// PNG files of `dir` whose name (without .png) is a frame number, by number.
StatusOr<std::map<int64_t, std::string>> NumberedPngs(const std::string& dir) {
  ROUGHLABEL_ASSIGN_OR_RETURN(const std::vector<std::string> names, io::ListFiles(dir, ".png"));
  std::map<int64_t, std::string> files;
  for (const std::string& name : names) {
    const std::string stem = fs::path(name).stem().string();
    if (stem.empty() || stem.size() > 18 || !std::all_of(stem.begin(), stem.end(), [](char c) {
          return std::isdigit(static_cast<unsigned char>(c));
        })) {
      continue;
    }
    const std::string path = Absolute(dir + "/" + name);
    const auto [it, inserted] = files.emplace(std::stoll(stem), path);
    if (!inserted) {
      return Status::Error(path + " and " + it->second + " have the same frame number");
    }
  }
  return files;
}

void AddFrequencies(const dataset::ClassFrequencies& from, dataset::ClassFrequencies* to) {
  for (int c = 0; c < to->num_classes; ++c) {
    to->class_pixels[c] += from.class_pixels[c];
    to->image_pixels[c] += from.image_pixels[c];
    to->images[c] += from.images[c];
  }
  to->total_images += from.total_images;
}

nlohmann::json WeightsJson(const dataset::ClassWeights& w, const dataset::ClassFrequencies& f,
                           int ignore_label, const std::string& computed_over) {
  nlohmann::json j;
  j["equation"] = "median-frequency balancing, thesis eq. 5.3";
  j["computed_over"] = computed_over;
  j["num_classes"] = f.num_classes;
  j["ignore_label"] = ignore_label;
  j["weights"] = w.weight;
  j["frequency"] = w.frequency;
  j["median_frequency"] = w.median_frequency;
  j["present"] = w.present;
  j["class_pixels"] = f.class_pixels;
  j["images_with_class"] = f.images;
  j["images"] = f.total_images;
  j["caffe_loss_param"] = dataset::CaffeLossParam(w, ignore_label);
  return j;
}

// Refuses to replace anything but an earlier dataset (marked by dataset.json) or an empty dir.
Status CheckReplaceable(const std::string& out) {
  std::error_code ec;
  if (!fs::exists(out, ec)) return Status::Ok();
  if (!fs::is_directory(out, ec)) {
    return Status::Error("--out " + out + " exists and is not a directory; choose another --out");
  }
  if (fs::is_empty(out, ec) || fs::exists(out + "/dataset.json", ec)) return Status::Ok();
  return Status::Error("--out " + out +
                       " exists and is not an earlier `roughlabel dataset` output (no "
                       "dataset.json); choose an empty or new directory");
}

struct ListKind {
  const char* name;
  bool enabled;
};

class Builder {
 public:
  Builder(const DatasetOptions& o, std::vector<Frame>* frames, DatasetSummary* s)
      : o_(o), frames_(*frames), s_(*s) {}

  Status Write(const std::string& partial, const std::string& final_out);

 private:
  Status WriteFrame(Frame& f, const std::string& partial, std::ostringstream& patches_csv);
  Status WriteLists(const std::string& dir, const std::string& final_out,
                    const std::vector<const Frame*>& frames);

  const DatasetOptions& o_;
  std::vector<Frame>& frames_;
  DatasetSummary& s_;
  std::map<std::string, cv::Rect> windows_;
};

Status Builder::WriteFrame(Frame& f, const std::string& partial, std::ostringstream& patches_csv) {
  ROUGHLABEL_ASSIGN_OR_RETURN(const cv::Mat image, io::ReadImage(f.image_path));
  ROUGHLABEL_ASSIGN_OR_RETURN(const cv::Mat labels, io::ReadImage(f.label_path));
  if (image.depth() != CV_8U || (image.channels() != 3 && image.channels() != 1)) {
    return Status::Error(f.image_path + ": expected an 8-bit RGB or grey image");
  }
  if (image.size() != labels.size()) {
    std::ostringstream s;
    s << "size mismatch: image " << f.image_path << " is " << image.cols << "x" << image.rows
      << " but label " << f.label_path << " is " << labels.cols << "x" << labels.rows;
    return Status::Error(s.str());
  }
  const std::string name = f.name + ".png";
  if (o_.write_resized) {
    ROUGHLABEL_RETURN_IF_ERROR(io::WriteImageAtomic(
        partial + "/resized/images/" + name, dataset::ResizeNearest(image, o_.resized_size)));
    ROUGHLABEL_RETURN_IF_ERROR(io::WriteImageAtomic(
        partial + "/resized/labels/" + name, dataset::ResizeNearest(labels, o_.resized_size)));
  }
  if (o_.write_subimage) {
    auto window =
        dataset::BottomCentredWindow(image.size(), o_.subimage_width_px, o_.subimage_height_px);
    if (!window.ok()) return window.status().WithContext(f.image_path);
    windows_[f.name] = *window;
    ROUGHLABEL_RETURN_IF_ERROR(
        io::WriteImageAtomic(partial + "/subimage/images/" + name, image(*window).clone()));
    ROUGHLABEL_RETURN_IF_ERROR(
        io::WriteImageAtomic(partial + "/subimage/labels/" + name, labels(*window).clone()));
  }
  if (o_.write_patches) {
    dataset::PatchOptions po = o_.patches;
    po.num_classes = o_.num_classes;
    po.ignore_value = o_.EffectiveIgnore();
    auto patches = dataset::SamplePatches(labels, po);
    if (!patches.ok()) return patches.status().WithContext(f.label_path);
    for (const dataset::Patch& p : *patches) {
      char buf[64];
      std::snprintf(buf, sizeof(buf), "%s_y%04d_x%04d.png", f.name.c_str(), p.centre_y, p.centre_x);
      const std::string rel = std::string("patches/images/") + buf;
      ROUGHLABEL_RETURN_IF_ERROR(io::WriteImageAtomic(partial + "/" + rel, image(p.rect).clone()));
      char row[256];
      std::snprintf(row, sizeof(row), "%s,%lld,%s,%d,%d,%.4f,%.6f,%ld,%.6f,%d\n", rel.c_str(),
                    static_cast<long long>(f.index), dataset::SplitName(f.split), p.centre_x,
                    p.centre_y, p.labeled_fraction, p.mean_label, std::lround(p.mean_label),
                    f.speed_mps, f.session);
      patches_csv << row;
      ++s_.patches;
    }
  }
  return Status::Ok();
}

Status Builder::WriteLists(const std::string& dir, const std::string& final_out,
                           const std::vector<const Frame*>& frames) {
  const ListKind kinds[] = {
      {"full", true}, {"resized", o_.write_resized}, {"subimage", o_.write_subimage}};
  for (const ListKind& kind : kinds) {
    if (!kind.enabled) continue;
    for (Split split : kSplits) {
      std::string text;
      for (const Frame* f : frames) {
        if (f->split != split) continue;
        const std::string name = f->name + ".png";
        if (std::string(kind.name) == "full") {
          text += f->image_path + " " + f->label_path + "\n";
        } else {
          const std::string base = final_out + "/" + kind.name;
          text += base + "/images/" + name + " " + base + "/labels/" + name + "\n";
        }
      }
      ROUGHLABEL_RETURN_IF_ERROR(io::WriteFileAtomic(
          dir + "/" + kind.name + "_" + dataset::SplitName(split) + ".txt", text));
    }
  }
  return Status::Ok();
}

Status Builder::Write(const std::string& partial, const std::string& final_out) {
  const int ignore = o_.EffectiveIgnore();
  for (const char* sub : {"lists", "resized/images", "resized/labels", "subimage/images",
                          "subimage/labels", "patches/images"}) {
    const std::string d = sub;
    if (d.rfind("resized", 0) == 0 && !o_.write_resized) continue;
    if (d.rfind("subimage", 0) == 0 && !o_.write_subimage) continue;
    if (d.rfind("patches", 0) == 0 && !o_.write_patches) continue;
    ROUGHLABEL_RETURN_IF_ERROR(io::MakeDirectories(partial + "/" + d));
  }
  std::ostringstream patches_csv;
  patches_csv << "patch,index,split,centre_x,centre_y,labeled_fraction,mean_label,"
                 "class_of_mean,speed_mps,session\n";
  std::ostringstream manifest;
  manifest << "index,split,speed_mps,speed_kmh,bracket,labeled_pixels,image,label,"
              "resized_image,resized_label,subimage_image,subimage_label,subimage_x,"
              "subimage_y,session\n";
  const std::vector<dataset::SpeedBracket> brackets = dataset::MakeSpeedBrackets(o_.brackets);
  for (Frame& f : frames_) {
    ROUGHLABEL_RETURN_IF_ERROR(WriteFrame(f, partial, patches_csv));
    const std::string name = f.name + ".png";
    char speed[64];
    std::snprintf(speed, sizeof(speed), "%.4f,%.3f", f.speed_mps, f.speed_mps * 3.6);
    manifest << f.index << "," << dataset::SplitName(f.split) << "," << speed << ","
             << (f.bracket >= 0 && o_.write_brackets ? brackets[f.bracket].name : "") << ","
             << f.labeled_pixels << "," << f.image_path << "," << f.label_path << ",";
    if (o_.write_resized)
      manifest << "resized/images/" << name << ",resized/labels/" << name;
    else
      manifest << ",";
    manifest << ",";
    if (o_.write_subimage) {
      const cv::Rect w = windows_.at(f.name);
      manifest << "subimage/images/" << name << ",subimage/labels/" << name << "," << w.x << ","
               << w.y;
    } else {
      manifest << ",,,";
    }
    manifest << "," << f.session << "\n";
  }
  ROUGHLABEL_RETURN_IF_ERROR(io::WriteFileAtomic(partial + "/manifest.csv", manifest.str()));
  if (o_.write_patches) {
    ROUGHLABEL_RETURN_IF_ERROR(
        io::WriteFileAtomic(partial + "/patches/patches.csv", patches_csv.str()));
  }
  std::vector<const Frame*> all;
  for (const Frame& f : frames_) all.push_back(&f);
  ROUGHLABEL_RETURN_IF_ERROR(WriteLists(partial + "/lists", final_out, all));

  // Class weights over the training frames (the whole set if there are none).
  auto weights_over = [&](const std::vector<const Frame*>& set, std::string* over) {
    dataset::ClassFrequencies f(o_.num_classes);
    int train = 0;
    for (const Frame* fr : set) {
      if (fr->split == Split::kTrain) {
        AddFrequencies(fr->frequencies, &f);
        ++train;
      }
    }
    *over = std::to_string(train) + " training frames";
    if (train == 0) {
      for (const Frame* fr : set) AddFrequencies(fr->frequencies, &f);
      *over = "all " + std::to_string(set.size()) + " frames (no training frame)";
    }
    return f;
  };
  std::string over;
  const dataset::ClassFrequencies freq = weights_over(all, &over);
  s_.weights = dataset::MedianFrequencyWeights(freq);
  const nlohmann::json weights_json = WeightsJson(s_.weights, freq, ignore, over);
  ROUGHLABEL_RETURN_IF_ERROR(
      io::WriteFileAtomic(partial + "/class_weights.json", weights_json.dump(2) + "\n"));
  ROUGHLABEL_RETURN_IF_ERROR(io::WriteFileAtomic(partial + "/class_weights.prototxt",
                                                 dataset::CaffeLossParam(s_.weights, ignore)));

  nlohmann::json brackets_json = nlohmann::json::array();
  if (o_.write_brackets && s_.has_speed) {
    for (size_t b = 0; b < brackets.size(); ++b) {
      std::vector<const Frame*> in;
      for (const Frame& f : frames_) {
        if (f.bracket == static_cast<int>(b)) in.push_back(&f);
      }
      BracketSummary bs;
      bs.name = brackets[b].name;
      for (const Frame* f : in) ++bs.frames[static_cast<int>(f->split)];
      nlohmann::json bj = {
          {"name", bs.name},
          {"low_kmh", brackets[b].low_kmh},
          {"high_kmh", brackets[b].high_kmh},
          {"frames", {{"train", bs.frames[0]}, {"val", bs.frames[1]}, {"test", bs.frames[2]}}}};
      if (!in.empty()) {
        const std::string dir = partial + "/brackets/" + bs.name;
        ROUGHLABEL_RETURN_IF_ERROR(io::MakeDirectories(dir));
        ROUGHLABEL_RETURN_IF_ERROR(WriteLists(dir, final_out, in));
        std::string bover;
        const dataset::ClassFrequencies bf = weights_over(in, &bover);
        bs.weights = dataset::MedianFrequencyWeights(bf);
        ROUGHLABEL_RETURN_IF_ERROR(
            io::WriteFileAtomic(dir + "/class_weights.json",
                                WeightsJson(bs.weights, bf, ignore, bover).dump(2) + "\n"));
        ROUGHLABEL_RETURN_IF_ERROR(io::WriteFileAtomic(
            dir + "/class_weights.prototxt", dataset::CaffeLossParam(bs.weights, ignore)));
        bj["weights"] = bs.weights.weight;
      }
      brackets_json.push_back(bj);
      s_.brackets.push_back(bs);
    }
  }

  nlohmann::json j;
  j["version"] = kVersion;
  j["labels_dirs"] = nlohmann::json::array();
  for (const std::string& dir : o_.labels_dirs) j["labels_dirs"].push_back(Absolute(dir));
  j["label_subdir"] = o_.label_subdir;
  j["num_classes"] = o_.num_classes;
  j["ignore_label"] = ignore;
  j["frames_listed"] = s_.frames_listed;
  j["frames_used"] = s_.frames_used;
  j["frames_unlabeled"] = s_.frames_unlabeled;
  j["frames_without_speed"] = s_.frames_without_speed;
  j["split"] = {
      {"by", o_.split.keep_runs_together ? "run" : "frame"},
      {"seed", o_.split.seed},
      {"train_fraction", o_.split.train_fraction},
      {"val_fraction", o_.split.val_fraction},
      {"max_block_frames", o_.split.max_block_frames},
      {"blocks", s_.split_blocks},
      {"frames",
       {{"train", s_.split_frames[0]}, {"val", s_.split_frames[1]}, {"test", s_.split_frames[2]}}}};
  j["class_weights"] = s_.weights.weight;
  j["speed_brackets"] = brackets_json;
  j["bracket_kmh"] = o_.brackets.width_kmh;
  j["resized"] = o_.write_resized ? nlohmann::json{{"width", o_.resized_size.width},
                                                   {"height", o_.resized_size.height},
                                                   {"interpolation", "nearest"}}
                                  : nlohmann::json(nullptr);
  j["subimage"] = o_.write_subimage ? nlohmann::json{{"width", o_.subimage_width_px},
                                                     {"height", o_.subimage_height_px},
                                                     {"placement", "bottom-centred"}}
                                    : nlohmann::json(nullptr);
  if (o_.write_patches) {
    const dataset::PatchOptions& p = o_.patches;
    j["patches"] = {{"count", s_.patches},
                    {"size_px", p.patch_size_px},
                    {"stride_px", p.stride_px},
                    {"region_width_px", p.region_width_px},
                    {"region_height_px", p.region_height_px},
                    {"bottom_margin_px", p.bottom_margin_px},
                    {"min_labeled_fraction", p.min_labeled_fraction}};
  } else {
    j["patches"] = nullptr;
  }
  // dataset.json last: it marks a complete dataset.
  return io::WriteFileAtomic(partial + "/dataset.json", j.dump(2) + "\n");
}

// Pass 1 for one session: reads its labels (class counts, validity) and appends its frames.
// Nothing is written.
Status ReadSession(const DatasetOptions& o, int session, bool multi, DatasetSummary* summary,
                   std::vector<Frame>* frames) {
  const std::string& dir = o.labels_dirs[session];
  if (!IsDirectory(dir)) return Status::Error("--labels " + dir + " is not a directory");
  const std::string label_dir = dir + "/" + o.label_subdir;
  const std::string image_dir = dir + "/" + o.image_subdir;
  for (const std::string& d : {label_dir, image_dir}) {
    if (!IsDirectory(d)) {
      return Status::Error(d +
                           " is missing; --labels must be a `roughlabel label` output "
                           "directory (SPEC §10)");
    }
  }
  const int ignore = o.EffectiveIgnore();
  ROUGHLABEL_ASSIGN_OR_RETURN(const auto label_files, NumberedPngs(label_dir));
  ROUGHLABEL_ASSIGN_OR_RETURN(const auto image_files, NumberedPngs(image_dir));
  std::vector<dataset::FrameRecord> records;
  const std::string frames_csv = dir + "/frames.csv";
  if (io::FileExists(frames_csv)) {
    ROUGHLABEL_ASSIGN_OR_RETURN(const std::string text, io::ReadFile(frames_csv));
    ROUGHLABEL_ASSIGN_OR_RETURN(dataset::FramesTable table,
                                dataset::ParseFramesCsv(text, frames_csv));
    summary->has_speed = summary->has_speed || table.has_speed;
    records = std::move(table.frames);
  } else {
    for (const auto& [index, path] : label_files) {
      dataset::FrameRecord r;
      r.index = index;
      r.mean_speed_mps = std::nan("");
      records.push_back(r);
    }
  }
  std::stable_sort(records.begin(), records.end(),
                   [](const auto& a, const auto& b) { return a.index < b.index; });
  for (size_t k = 1; k < records.size(); ++k) {
    if (records[k].index == records[k - 1].index) {
      return Status::Error(frames_csv + ": frame " + std::to_string(records[k].index) +
                           " is listed twice");
    }
  }
  summary->frames_listed += static_cast<int>(records.size());
  const size_t first = frames->size();
  for (const dataset::FrameRecord& r : records) {
    const auto label = label_files.find(r.index);
    // frames.csv is authoritative: a frame with a reason has no label (even if a stale label
    // file is there). Only labels_imu is promised for every labeled frame; other label kinds
    // (labels_p2p needs depth) may be missing for some.
    if (!r.reason.empty() || r.labeled_pixels == 0) {
      ++summary->frames_unlabeled;
      continue;
    }
    if (label == label_files.end()) {
      if (o.label_subdir != "labels_imu") {
        ++summary->frames_unlabeled;
        continue;
      }
      return Status::Error(frames_csv + " lists frame " + std::to_string(r.index) +
                           " as labeled but " + label_dir + "/" + FrameName(r.index) +
                           ".png is missing");
    }
    Frame f;
    f.session = session;
    f.index = r.index;
    f.name = (multi ? "s" + std::to_string(session) + "_" : std::string()) + FrameName(r.index);
    f.speed_mps = r.mean_speed_mps;
    f.label_path = label->second;
    ROUGHLABEL_ASSIGN_OR_RETURN(const cv::Mat labels, io::ReadImage(f.label_path));
    ROUGHLABEL_RETURN_IF_ERROR(evaluation::CheckClassImage(labels, o.num_classes, ignore, "label")
                                   .WithContext(f.label_path));
    f.frequencies = dataset::ClassFrequencies(o.num_classes);
    ROUGHLABEL_RETURN_IF_ERROR(
        dataset::AddLabelImage(labels, ignore, &f.frequencies).WithContext(f.label_path));
    for (int64_t n : f.frequencies.class_pixels) f.labeled_pixels += n;
    if (f.labeled_pixels == 0) {
      ++summary->frames_unlabeled;
      continue;
    }
    const auto image = image_files.find(r.index);
    if (image == image_files.end()) {
      return Status::Error(f.label_path + " has no image: expected " + image_dir + "/" +
                           FrameName(r.index) + ".png");
    }
    f.image_path = image->second;
    f.bracket = dataset::SpeedBracketIndex(f.speed_mps, o.brackets);
    if (f.bracket < 0) ++summary->frames_without_speed;
    frames->push_back(std::move(f));
  }
  if (frames->size() == first) {
    return Status::Error("no labeled frames in " + label_dir + " (" +
                         std::to_string(records.size()) + " listed)");
  }
  return Status::Ok();
}

}  // namespace

StatusOr<DatasetSummary> BuildDataset(const DatasetOptions& o) {
  if (o.num_classes <= 0 || o.num_classes > 65535) {
    return Status::Error("--num_classes must be in 1..65535, got " + std::to_string(o.num_classes));
  }
  if (o.labels_dirs.empty()) return Status::Error("--labels DIR[,DIR...] is required");
  if (o.out_dir.empty()) return Status::Error("--out DIR is required");
  const std::string out = Absolute(o.out_dir);
  for (const std::string& dir : o.labels_dirs) {
    if (out == Absolute(dir)) return Status::Error("--out must differ from --labels " + dir);
  }
  ROUGHLABEL_RETURN_IF_ERROR(CheckReplaceable(out));
  DatasetSummary summary;
  summary.out_dir = out;
  std::vector<Frame> frames;
  const bool multi = o.labels_dirs.size() > 1;
  for (size_t session = 0; session < o.labels_dirs.size(); ++session) {
    ROUGHLABEL_RETURN_IF_ERROR(ReadSession(o, static_cast<int>(session), multi, &summary, &frames));
  }
  summary.frames_used = static_cast<int>(frames.size());
  // Split on indices made increasing over the sessions, with a gap between sessions so that
  // no run spans two of them.
  std::vector<int64_t> indices;
  int64_t offset = 0;
  for (size_t k = 0; k < frames.size(); ++k) {
    if (k > 0 && frames[k].session != frames[k - 1].session) offset = indices.back() + 2;
    indices.push_back(offset + frames[k].index);
  }
  ROUGHLABEL_ASSIGN_OR_RETURN(const std::vector<Split> splits,
                              dataset::AssignSplits(indices, o.split));
  summary.split_blocks = static_cast<int>(dataset::MakeSplitBlocks(indices, o.split).size());
  for (size_t k = 0; k < frames.size(); ++k) {
    frames[k].split = splits[k];
    ++summary.split_frames[static_cast<int>(splits[k])];
  }

  // Pass 2: write everything into a sibling directory, then swap it into place.
  const std::string partial = out + ".partial." + std::to_string(getpid());
  std::error_code ec;
  fs::remove_all(partial, ec);
  ROUGHLABEL_RETURN_IF_ERROR(io::MakeDirectories(partial));
  Builder builder(o, &frames, &summary);
  Status status = builder.Write(partial, out);
  if (status.ok()) {
    fs::remove_all(out, ec);  // CheckReplaceable: empty or an earlier dataset
    fs::rename(partial, out, ec);
    if (ec) status = Status::Error("cannot rename " + partial + " to " + out + ": " + ec.message());
  }
  if (!status.ok()) {
    fs::remove_all(partial, ec);
    return status;
  }
  return summary;
}

std::string FormatDatasetSummary(const DatasetSummary& s) {
  std::ostringstream out;
  out << "dataset " << s.out_dir << "\n"
      << s.frames_used << " labeled frames used of " << s.frames_listed << " listed ("
      << s.frames_unlabeled << " without labels)\n"
      << "split in " << s.split_blocks << " blocks: train " << s.split_frames[0] << ", val "
      << s.split_frames[1] << ", test " << s.split_frames[2] << "\n";
  if (s.split_frames[1] == 0 || s.split_frames[2] == 0) {
    out << "warning: an empty split; too few blocks for the fractions: lower "
           "--split_block_frames, add sessions, or use --split_by=frame\n";
  }
  char buf[64];
  out << "class weights (eq. 5.3, training frames):";
  for (size_t c = 0; c < s.weights.weight.size(); ++c) {
    std::snprintf(buf, sizeof(buf), " %.4f", s.weights.weight[c]);
    out << buf << (s.weights.present[c] ? "" : "(absent)");
  }
  out << "\n";
  if (!s.has_speed) out << "no speed column in frames.csv: no speed brackets\n";
  for (const BracketSummary& b : s.brackets) {
    out << "  " << b.name << ": train " << b.frames[0] << ", val " << b.frames[1] << ", test "
        << b.frames[2] << "\n";
  }
  if (s.frames_without_speed > 0) {
    out << s.frames_without_speed << " frames without a speed are in no bracket\n";
  }
  out << s.patches << " patches\n";
  return out.str();
}

}  // namespace roughlabel::pipeline
