#include "roughlabel/io/bag_reader.h"

#include <geometry_msgs/TwistStamped.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <deque>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>

#include "ros_deserialize.h"
#include "ros_messages.h"

namespace roughlabel::io {

using internal::ToSeconds;

struct BagReader::Impl {
  mutable rosbag::Bag bag;
  // topic -> type, from the connection records.
  std::map<std::string, std::string> topic_types;
};

namespace {

constexpr int kReorderWindow = 8;  // frames held back to restore stamp order

// rosbag::Bag loads and unloads its encryptor plugin through pluginlib in its constructor,
// open() and destructor, and pluginlib's class loader is not thread-safe: two bags opened at
// once in one process (`batch --jobs 2`) crashed in rcutils_unload_shared_library. Every
// Bag's construction, opening and destruction holds this lock; reading does not.
std::mutex& BagLifecycleMutex() {
  static std::mutex mutex;
  return mutex;
}

// Header stamp, or the receive time where it is zero (SPEC §2).
double StampOrReceive(const ros::Time& header, const rosbag::MessageInstance& m,
                      StampStats* stats) {
  if (header.isZero()) {
    if (stats) ++stats->zero_stamps;
    return ToSeconds(m.getTime());
  }
  return ToSeconds(header);
}

// Counts out-of-order and duplicate stamps in arrival order, then sorts by stamp (stable).
template <typename T>
void SortByStamp(std::vector<T>* samples, StampStats* stats) {
  if (stats) {
    stats->count = static_cast<int>(samples->size());
    for (size_t i = 1; i < samples->size(); ++i) {
      if ((*samples)[i].t_s < (*samples)[i - 1].t_s) ++stats->out_of_order;
      if ((*samples)[i].t_s == (*samples)[i - 1].t_s) ++stats->duplicates;
    }
  }
  std::stable_sort(samples->begin(), samples->end(),
                   [](const T& a, const T& b) { return a.t_s < b.t_s; });
}

std::string Describe(const std::exception& e) {
  std::string what = e.what();
  return what.empty() ? "unknown rosbag error" : what;
}

// Field names of a message definition's first field: "Header header" means the serialized
// message starts with seq (uint32), stamp.sec (uint32), stamp.nsec (uint32).
bool StartsWithHeader(const std::string& definition) {
  std::istringstream lines(definition);
  std::string line;
  while (std::getline(lines, line)) {
    const size_t start = line.find_first_not_of(" \t");
    if (start == std::string::npos || line[start] == '#') continue;
    std::istringstream fields(line.substr(start));
    std::string type, name;
    fields >> type >> name;
    return (type == "Header" || type == "std_msgs/Header") && name == "header";
  }
  return false;
}

// The header stamp of a message whose definition starts with `Header header`, read from the
// serialized bytes (seq, stamp.sec, stamp.nsec) without knowing the message type; nullopt
// when the stamp is zero. `buffer` is reused between calls.
std::optional<double> RawHeaderStamp(const rosbag::MessageInstance& m,
                                     std::vector<uint8_t>* buffer) {
  buffer->resize(m.size());
  ros::serialization::OStream stream(buffer->data(), static_cast<uint32_t>(buffer->size()));
  m.write(stream);
  uint32_t sec = 0, nsec = 0;
  if (buffer->size() >= 12) {
    std::memcpy(&sec, buffer->data() + 4, 4);
    std::memcpy(&nsec, buffer->data() + 8, 4);
  }
  if (sec == 0 && nsec == 0) return std::nullopt;
  return ros::Time(sec, nsec).toSec();
}

// The message of `m` as an M, deserialized through BoundedIStream (ros_deserialize.h);
// nullopt when `m` is not an M. `buffer` is reused between calls.
template <typename M>
StatusOr<std::optional<M>> ReadMessage(const rosbag::MessageInstance& m,
                                       std::vector<uint8_t>* buffer) {
  if (!m.isType<M>()) return std::optional<M>();
  buffer->resize(m.size());
  ros::serialization::OStream stream(buffer->data(), static_cast<uint32_t>(buffer->size()));
  m.write(stream);
  M msg;
  ROUGHLABEL_RETURN_IF_ERROR(internal::DeserializeMessage(
      buffer->data(), buffer->size(), &msg,
      m.getTopic() + " at " + std::to_string(ToSeconds(m.getTime())) + " s (bag time)"));
  return std::optional<M>(std::move(msg));
}

}  // namespace

BagReader::BagReader(std::unique_ptr<Impl> impl, std::string path)
    : impl_(std::move(impl)), path_(std::move(path)) {}
BagReader::~BagReader() {
  std::lock_guard<std::mutex> lock(BagLifecycleMutex());
  impl_.reset();
}

StatusOr<std::unique_ptr<BagReader>> BagReader::Open(const std::string& path) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0) {
    return Status::Error("bag " + path + " does not exist; check the path");
  }
  if (!S_ISREG(st.st_mode)) return Status::Error("bag " + path + " is not a regular file");
  ROUGHLABEL_RETURN_IF_ERROR(internal::CheckRecordHeaders(path));
  std::lock_guard<std::mutex> lock(BagLifecycleMutex());
  auto impl = std::make_unique<Impl>();
  try {
    impl->bag.open(path, rosbag::bagmode::Read);
    rosbag::View all(impl->bag);
    for (const rosbag::ConnectionInfo* c : all.getConnections()) {
      impl->topic_types[c->topic] = c->datatype;
    }
  } catch (const std::exception& e) {
    return Status::Error("cannot read bag " + path + ": " + Describe(e) +
                         " (truncated or corrupt? try `rosbag reindex` on a copy)");
  }
  return std::unique_ptr<BagReader>(new BagReader(std::move(impl), path));
}

uint64_t BagReader::size_bytes() const {
  struct stat st {};
  return stat(path_.c_str(), &st) == 0 ? static_cast<uint64_t>(st.st_size) : 0;
}

std::vector<std::pair<std::string, std::string>> BagReader::Topics() const {
  return {impl_->topic_types.begin(), impl_->topic_types.end()};
}

Status BagReader::RequireTopic(const std::string& topic,
                               const std::vector<std::string>& types) const {
  auto list_types = [&types]() {
    std::string s;
    for (const auto& t : types) s += (s.empty() ? "" : " or ") + t;
    return s;
  };
  const auto it = impl_->topic_types.find(topic);
  if (it == impl_->topic_types.end()) {
    std::string present;
    for (const auto& [name, type] : impl_->topic_types) {
      present += (present.empty() ? "" : ", ") + name + " (" + type + ")";
    }
    return Status::Error("topic " + topic + " (" + list_types() + ") is not in " + path_ +
                         "; topics present: " + (present.empty() ? "none" : present) +
                         ". Set it in the rig file's `topics:` or with --topic_* flags");
  }
  if (std::find(types.begin(), types.end(), it->second) == types.end()) {
    return Status::Error("topic " + topic + " in " + path_ + " has type " + it->second +
                         ", expected " + list_types());
  }
  return Status::Ok();
}

StatusOr<BagSummary> BagReader::Summarize() const {
  BagSummary summary;
  summary.path = path_;
  summary.size_bytes = size_bytes();
  ROUGHLABEL_ASSIGN_OR_RETURN(summary.compression, internal::ScanChunkCompression(path_));
  struct Acc {
    TopicSummary s;
    std::vector<double> stamps;
    double sum_offset = 0.0;
  };
  std::map<std::string, Acc> acc;
  try {
    rosbag::View view(impl_->bag);
    if (view.size() > 0) {
      summary.start_s = ToSeconds(view.getBeginTime());
      summary.end_s = ToSeconds(view.getEndTime());
      summary.duration_s = summary.end_s - summary.start_s;
    }
    std::vector<uint8_t> buffer;
    for (const rosbag::MessageInstance& m : view) {
      Acc& a = acc[m.getTopic()];
      if (a.s.name.empty()) {
        a.s.name = m.getTopic();
        a.s.type = m.getDataType();
        a.s.has_header = StartsWithHeader(m.getMessageDefinition());
      }
      const double receive_s = ToSeconds(m.getTime());
      double stamp_s = receive_s;
      if (a.s.has_header) {
        const std::optional<double> header = RawHeaderStamp(m, &buffer);
        if (header) {
          stamp_s = *header;
        } else {
          ++a.s.stamps.zero_stamps;
        }
      }
      const double offset = stamp_s - receive_s;
      a.sum_offset += offset;
      a.s.max_abs_header_minus_receive_s =
          std::max(a.s.max_abs_header_minus_receive_s, std::abs(offset));
      a.stamps.push_back(stamp_s);
    }
  } catch (const std::exception& e) {
    return Status::Error("error reading " + path_ + ": " + Describe(e) +
                         " (truncated or corrupt bag?)");
  }
  for (auto& [name, a] : acc) {
    TopicSummary& s = a.s;
    s.count = static_cast<int>(a.stamps.size());
    s.stamps.count = s.count;
    for (size_t i = 1; i < a.stamps.size(); ++i) {
      if (a.stamps[i] < a.stamps[i - 1]) ++s.stamps.out_of_order;
      if (a.stamps[i] == a.stamps[i - 1]) ++s.stamps.duplicates;
    }
    std::sort(a.stamps.begin(), a.stamps.end());
    if (!a.stamps.empty()) {
      s.first_stamp_s = a.stamps.front();
      s.last_stamp_s = a.stamps.back();
      s.mean_header_minus_receive_s = a.sum_offset / s.count;
    }
    for (size_t i = 1; i < a.stamps.size(); ++i) {
      s.largest_gap_s = std::max(s.largest_gap_s, a.stamps[i] - a.stamps[i - 1]);
    }
    const double span = s.last_stamp_s - s.first_stamp_s;
    s.rate_hz = (s.count > 1 && span > 0) ? (s.count - 1) / span : 0.0;
    summary.topics.push_back(s);
  }
  return summary;
}

StatusOr<std::vector<ImuSample>> BagReader::ReadImu(const std::string& topic,
                                                    StampStats* stats) const {
  ROUGHLABEL_RETURN_IF_ERROR(RequireTopic(topic, {"sensor_msgs/Imu"}));
  std::vector<ImuSample> samples;
  StampStats local;
  try {
    rosbag::View view(impl_->bag, rosbag::TopicQuery(topic));
    samples.reserve(view.size());
    std::vector<uint8_t> buffer;
    for (const rosbag::MessageInstance& m : view) {
      ROUGHLABEL_ASSIGN_OR_RETURN(const auto msg, ReadMessage<sensor_msgs::Imu>(m, &buffer));
      if (!msg) return Status::Error(topic + ": message is not a sensor_msgs/Imu");
      ImuSample s = internal::ImuFromMessage(*msg);
      s.t_s = StampOrReceive(msg->header.stamp, m, &local);
      samples.push_back(s);
    }
  } catch (const std::exception& e) {
    return Status::Error("error reading " + topic + " from " + path_ + ": " + Describe(e));
  }
  SortByStamp(&samples, &local);
  if (stats) *stats = local;
  return samples;
}

StatusOr<std::vector<SpeedSample>> BagReader::ReadSpeed(const std::string& topic,
                                                        StampStats* stats) const {
  ROUGHLABEL_RETURN_IF_ERROR(
      RequireTopic(topic, {"nav_msgs/Odometry", "geometry_msgs/TwistStamped"}));
  std::vector<SpeedSample> samples;
  StampStats local;
  try {
    rosbag::View view(impl_->bag, rosbag::TopicQuery(topic));
    samples.reserve(view.size());
    std::vector<uint8_t> buffer;
    for (const rosbag::MessageInstance& m : view) {
      SpeedSample s;
      ROUGHLABEL_ASSIGN_OR_RETURN(const auto odom, ReadMessage<nav_msgs::Odometry>(m, &buffer));
      ROUGHLABEL_ASSIGN_OR_RETURN(const auto twist,
                                  ReadMessage<geometry_msgs::TwistStamped>(m, &buffer));
      if (odom) {
        s = internal::SpeedFromOdometry(*odom);
        s.t_s = StampOrReceive(odom->header.stamp, m, &local);
      } else if (twist) {
        s.t_s = StampOrReceive(twist->header.stamp, m, &local);
        s.speed_mps = twist->twist.linear.x;
        s.yaw_rate_radps = twist->twist.angular.z;
      } else {
        return Status::Error(topic + ": message is neither Odometry nor TwistStamped");
      }
      samples.push_back(s);
    }
  } catch (const std::exception& e) {
    return Status::Error("error reading " + topic + " from " + path_ + ": " + Describe(e));
  }
  SortByStamp(&samples, &local);
  if (stats) *stats = local;
  return samples;
}

StatusOr<std::optional<CameraInfoData>> BagReader::ReadCameraInfo(const std::string& topic) const {
  if (topic.empty() || impl_->topic_types.count(topic) == 0) {
    return std::optional<CameraInfoData>();
  }
  ROUGHLABEL_RETURN_IF_ERROR(RequireTopic(topic, {"sensor_msgs/CameraInfo"}));
  try {
    rosbag::View view(impl_->bag, rosbag::TopicQuery(topic));
    std::vector<uint8_t> buffer;
    for (const rosbag::MessageInstance& m : view) {
      ROUGHLABEL_ASSIGN_OR_RETURN(const auto msg, ReadMessage<sensor_msgs::CameraInfo>(m, &buffer));
      if (!msg) continue;
      ROUGHLABEL_ASSIGN_OR_RETURN(const CameraInfoData info,
                                  internal::CameraInfoFromMessage(*msg, topic + " in " + path_));
      return std::optional<CameraInfoData>(info);
    }
  } catch (const std::exception& e) {
    return Status::Error("error reading " + topic + " from " + path_ + ": " + Describe(e));
  }
  return std::optional<CameraInfoData>();
}

StatusOr<std::vector<double>> BagReader::ReadStamps(const std::string& topic,
                                                    StampStats* stats) const {
  if (impl_->topic_types.count(topic) == 0) {
    ROUGHLABEL_RETURN_IF_ERROR(RequireTopic(topic, {"any message type"}));
  }
  struct Stamp {
    double t_s;
  };
  std::vector<Stamp> stamps;
  StampStats local;
  try {
    rosbag::View view(impl_->bag, rosbag::TopicQuery(topic));
    std::vector<uint8_t> buffer;
    const bool has_header =
        view.size() > 0 && StartsWithHeader(view.begin()->getMessageDefinition());
    for (const rosbag::MessageInstance& m : view) {
      double t = ToSeconds(m.getTime());
      if (has_header) {
        const std::optional<double> header = RawHeaderStamp(m, &buffer);
        if (header) {
          t = *header;
        } else {
          ++local.zero_stamps;
        }
      }
      stamps.push_back({t});
    }
  } catch (const std::exception& e) {
    return Status::Error("error reading " + topic + " from " + path_ + ": " + Describe(e));
  }
  SortByStamp(&stamps, &local);
  if (stats) *stats = local;
  std::vector<double> out;
  out.reserve(stamps.size());
  for (const auto& s : stamps) out.push_back(s.t_s);
  return out;
}

namespace {

StatusOr<ImageFrame> DecodeFrame(const rosbag::MessageInstance& m, StampStats* stats,
                                 std::vector<uint8_t>* buffer, internal::ImageRole role) {
  ImageFrame frame;
  const std::string where = m.getTopic();
  ROUGHLABEL_ASSIGN_OR_RETURN(const auto img, ReadMessage<sensor_msgs::Image>(m, buffer));
  ROUGHLABEL_ASSIGN_OR_RETURN(const auto comp,
                              ReadMessage<sensor_msgs::CompressedImage>(m, buffer));
  if (img) {
    frame.stamp_s = StampOrReceive(img->header.stamp, m, stats);
    frame.encoding = img->encoding;
    ROUGHLABEL_ASSIGN_OR_RETURN(frame.image, internal::DecodeImage(*img, where, role));
  } else if (comp) {
    frame.stamp_s = StampOrReceive(comp->header.stamp, m, stats);
    frame.encoding = comp->format.find("compressedDepth") != std::string::npos ? "compressedDepth"
                     : comp->format.find("png") != std::string::npos           ? "png"
                                                                               : "jpeg";
    ROUGHLABEL_ASSIGN_OR_RETURN(frame.image, internal::DecodeCompressedImage(*comp, where, role));
  } else {
    return Status::Error(where + ": message is neither sensor_msgs/Image nor CompressedImage");
  }
  return frame;
}

void InsertByStamp(std::deque<ImageFrame>* queue, ImageFrame frame) {
  auto it = std::upper_bound(queue->begin(), queue->end(), frame.stamp_s,
                             [](double t, const ImageFrame& f) { return t < f.stamp_s; });
  queue->insert(it, std::move(frame));
}

}  // namespace

StatusOr<std::optional<ImageFrame>> BagReader::FirstFrame(const std::string& topic,
                                                          bool depth) const {
  ROUGHLABEL_RETURN_IF_ERROR(
      RequireTopic(topic, {"sensor_msgs/Image", "sensor_msgs/CompressedImage"}));
  try {
    rosbag::View view(impl_->bag, rosbag::TopicQuery(topic));
    std::vector<uint8_t> buffer;
    for (const rosbag::MessageInstance& m : view) {
      ROUGHLABEL_ASSIGN_OR_RETURN(
          ImageFrame frame,
          DecodeFrame(m, nullptr, &buffer,
                      depth ? internal::ImageRole::kDepth : internal::ImageRole::kColour));
      return std::optional<ImageFrame>(std::move(frame));
    }
  } catch (const std::exception& e) {
    return Status::Error("error reading " + topic + " from " + path_ + ": " + Describe(e));
  }
  return std::optional<ImageFrame>();
}

Status BagReader::ForEachFrame(const std::string& image_topic, const std::string& depth_topic,
                               const FrameVisitor& visit, double max_pair_dt_s, StampStats* stats,
                               bool paired_is_depth) const {
  const std::vector<std::string> image_types = {"sensor_msgs/Image", "sensor_msgs/CompressedImage"};
  ROUGHLABEL_RETURN_IF_ERROR(RequireTopic(image_topic, image_types));
  const bool use_depth = !depth_topic.empty();
  if (use_depth) ROUGHLABEL_RETURN_IF_ERROR(RequireTopic(depth_topic, image_types));

  StampStats local;
  std::deque<ImageFrame> images;  // held back to restore stamp order
  std::deque<ImageFrame> depths;  // candidates for pairing, sorted by stamp
  int next_index = 0;
  double last_emitted = -std::numeric_limits<double>::infinity();

  auto emit_front = [&]() -> Status {
    ImageFrame frame = std::move(images.front());
    images.pop_front();
    if (frame.stamp_s < last_emitted) ++local.out_of_order;  // later than the window
    if (frame.stamp_s == last_emitted) ++local.duplicates;
    last_emitted = std::max(last_emitted, frame.stamp_s);
    frame.index = next_index++;
    const ImageFrame* best = nullptr;
    for (const ImageFrame& d : depths) {
      const double dt = std::abs(d.stamp_s - frame.stamp_s);
      if (dt <= max_pair_dt_s && (!best || dt < std::abs(best->stamp_s - frame.stamp_s))) {
        best = &d;
      }
    }
    Status status = visit(frame, best);
    // Depth frames too old to pair with any later image are released.
    while (!depths.empty() && depths.front().stamp_s < last_emitted - max_pair_dt_s) {
      depths.pop_front();
    }
    return status;
  };

  try {
    std::vector<std::string> topics = {image_topic};
    if (use_depth) topics.push_back(depth_topic);
    rosbag::View view(impl_->bag, rosbag::TopicQuery(topics));
    std::vector<uint8_t> buffer;
    for (const rosbag::MessageInstance& m : view) {
      const bool is_image = m.getTopic() == image_topic;
      ROUGHLABEL_ASSIGN_OR_RETURN(
          ImageFrame frame,
          DecodeFrame(m, is_image ? &local : nullptr, &buffer,
                      is_image || !paired_is_depth ? internal::ImageRole::kColour
                                                   : internal::ImageRole::kDepth));
      if (is_image) {
        ++local.count;
        InsertByStamp(&images, std::move(frame));
      } else {
        InsertByStamp(&depths, std::move(frame));
        if (depths.size() > 4 * kReorderWindow) depths.pop_front();
      }
      // The window holds kReorderWindow images (and the depth around them) in memory.
      while (static_cast<int>(images.size()) > kReorderWindow) {
        ROUGHLABEL_RETURN_IF_ERROR(emit_front());
      }
    }
    while (!images.empty()) ROUGHLABEL_RETURN_IF_ERROR(emit_front());
  } catch (const std::exception& e) {
    return Status::Error("error reading " + image_topic + " from " + path_ + ": " + Describe(e) +
                         " (truncated or corrupt bag?)");
  }
  if (stats) *stats = local;
  return Status::Ok();
}

}  // namespace roughlabel::io
