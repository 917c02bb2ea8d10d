// Frame extraction (issue 16, "relabeling is cheap"): the RGB frames of one bag's image topic
// decoded once into a frames folder (io/frames_layout.h) that every later `label --frames` run
// of the session reads instead of the bag's images. The PNGs are the bytes `label` writes into
// its images/ (zlib level 1, NNNNNN = 0-based order of the image messages).
//
// Resumable: the manifest (with "complete": false) is written before any frame; a killed
// extraction is rerun over the same folder, keeps the frames already written, removes the dead
// run's temporary files, and ends byte-identical to an uninterrupted one. Two extractions into
// one folder at once are safe (each file is written under a temporary name and renamed; the
// bytes are the same), only wasteful.
#pragma once

#include <string>
#include <vector>

#include "roughlabel/core/rig.h"
#include "roughlabel/core/sensor_data.h"
#include "roughlabel/core/status.h"
#include "roughlabel/io/frames_layout.h"

namespace roughlabel::pipeline {

struct ExtractFramesOptions {
  std::string bag_path;
  std::string image_topic;  // sensor_msgs/Image or CompressedImage
  std::string frames_dir;
  // A folder extracted from another bag or topic (or holding frames without a manifest) is
  // refused unless this is set; then the extraction's own files there are removed first
  // (never any other file).
  bool overwrite = false;
  int threads = 1;        // PNG encoders (0 = every core)
  bool progress = false;  // one line on stderr when an extraction starts
  // When the bag's CameraInfo on this topic is distorted, the frames are stored rectified
  // (issue 18, as `label` reads them); empty = stored as published.
  std::string camera_info_topic;
  // The camera and lens used when the bag has no CameraInfo on that topic (a Kalibr camchain's
  // distortion, say); the default has none: frames stored as published.
  Rig rig;
};

// What a complete frames folder holds (its index and manifest).
struct ExtractedFrames {
  std::string frames_dir;
  std::vector<io::FramesIndexRow> rows;  // frames_index.csv, file order = label's visit order
  StampStats image_stamps;               // of the image topic, as io::BagReader counts them
  // The bag's checksum as `label`'s manifest records it (BagChecksum: method, value), computed
  // once at extraction so that a relabel does not reread a bag of hundreds of MB.
  std::string bag_checksum_method, bag_checksum;
  int frames_written = 0;  // PNGs this call wrote (0: the folder was complete already)
  bool extracted = false;  // this call read the bag's images (false: reused a complete folder)
};

// Makes `frames_dir` a complete extraction of (bag, image topic) unless it is one already, and
// returns its contents. Refuses (nothing touched): a folder extracted from another bag (size or
// sampled fingerprint, io/fingerprint.h; the path is not compared) or image topic, a folder
// with files but no frames manifest, one holding files the extraction does not write (unless
// it has the manifest), the bag itself or a folder inside it, an unwritable folder.
StatusOr<ExtractedFrames> ExtractFrames(const ExtractFramesOptions& options);

}  // namespace roughlabel::pipeline
