#include "roughlabel/io/files.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "roughlabel/io/float_tiff.h"

namespace roughlabel::io {
namespace fs = std::filesystem;

namespace {

std::string TempName(const std::string& path) {
  // Keep the extension last so encoders that look at it still work on the temp file.
  const fs::path p(path);
  return (p.parent_path() /
          (p.stem().string() + ".tmp" + std::to_string(getpid()) + p.extension().string()))
      .string();
}

Status RenameIntoPlace(const std::string& temp, const std::string& path) {
  std::error_code ec;
  fs::rename(temp, path, ec);
  if (ec) {
    fs::remove(temp, ec);
    return Status::Error("cannot move " + temp + " to " + path + ": " + ec.message());
  }
  return Status::Ok();
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

Status MakeDirectories(const std::string& path) {
  std::error_code ec;
  fs::create_directories(path, ec);
  if (ec) return Status::Error("cannot create directory " + path + ": " + ec.message());
  return Status::Ok();
}

bool FileExists(const std::string& path) {
  std::error_code ec;
  return fs::exists(path, ec);
}

StatusOr<std::string> ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::Error("cannot open " + path + " (does it exist and is it readable?)");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Status WriteFileAtomic(const std::string& path, const std::string& contents) {
  const std::string temp = TempName(path);
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out) return Status::Error("cannot write " + path + " (does the directory exist?)");
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    out.flush();
    if (!out) {
      std::remove(temp.c_str());
      return Status::Error("error writing " + path + " (disk full?)");
    }
  }
  return RenameIntoPlace(temp, path);
}

Status WriteImageAtomic(const std::string& path, const cv::Mat& image,
                        const std::vector<int>& params) {
  if (image.empty()) return Status::Error("refusing to write an empty image to " + path);
  const std::string ext = Lower(fs::path(path).extension().string());
  if ((ext == ".tif" || ext == ".tiff") && image.type() == CV_32FC1) {
    // OpenCV writes float TIFFs uncompressed; ours are deflated (float_tiff.h).
    ROUGHLABEL_ASSIGN_OR_RETURN(const std::string bytes, EncodeFloatTiff(image));
    return WriteFileAtomic(path, bytes);
  }
  cv::Mat to_encode;  // never aliases `image`: the caller's pixels stay RGB
  if (image.channels() == 3) {
    cv::cvtColor(image, to_encode, cv::COLOR_RGB2BGR);
  } else {
    to_encode = image;
  }
  std::vector<int> p = params;
  if (p.empty()) {
    if (ext == ".png") p = {cv::IMWRITE_PNG_COMPRESSION, 3};
    if (ext == ".jpg" || ext == ".jpeg") p = {cv::IMWRITE_JPEG_QUALITY, 90};
    if (ext == ".tif" || ext == ".tiff") p = {cv::IMWRITE_TIFF_COMPRESSION, 5};  // LZW
  }
  std::vector<uint8_t> bytes;
  try {
    if (!cv::imencode(ext, to_encode, bytes, p)) {
      return Status::Error("cannot encode image for " + path);
    }
  } catch (const cv::Exception& e) {
    return Status::Error("cannot encode image for " + path + ": " + e.what());
  }
  return WriteFileAtomic(path, std::string(bytes.begin(), bytes.end()));
}

StatusOr<cv::Mat> ReadImage(const std::string& path) {
  if (!FileExists(path)) return Status::Error("image " + path + " does not exist");
  cv::Mat image = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (image.empty()) return Status::Error("cannot decode image " + path + " (corrupt?)");
  if (image.channels() == 3) cv::cvtColor(image, image, cv::COLOR_BGR2RGB);
  if (image.channels() == 4) cv::cvtColor(image, image, cv::COLOR_BGRA2RGB);
  return image;
}

StatusOr<std::vector<std::string>> ListFiles(const std::string& dir, const std::string& suffix) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return Status::Error(dir + " is not a directory");
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (!entry.is_regular_file()) continue;
    const std::string name = entry.path().filename().string();
    if (name.size() >= suffix.size() &&
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0 &&
        name.find(".tmp") == std::string::npos) {
      names.push_back(name);
    }
  }
  if (ec) return Status::Error("cannot list " + dir + ": " + ec.message());
  std::sort(names.begin(), names.end());
  return names;
}

StatusOr<Path> ReadTrajectoryCsv(const std::string& path) {
  ROUGHLABEL_ASSIGN_OR_RETURN(const std::string text, ReadFile(path));
  std::istringstream lines(text);
  std::string line;
  Path trajectory;
  int line_number = 0;
  while (std::getline(lines, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    if (line_number == 1 && (line[0] == 't' || std::isalpha(static_cast<unsigned char>(line[0]))))
      continue;  // header
    std::istringstream fields(line);
    PathSample s;
    char c1 = 0, c2 = 0, c3 = 0;
    if (!(fields >> s.t_s >> c1 >> s.x_m >> c2 >> s.y_m >> c3 >> s.theta_rad) || c1 != ',' ||
        c2 != ',' || c3 != ',') {
      return Status::Error(path + ":" + std::to_string(line_number) +
                           ": expected `t,x,y,theta`, got '" + line + "'");
    }
    if (!trajectory.empty() && s.t_s <= trajectory.back().t_s) {
      return Status::Error(path + ":" + std::to_string(line_number) +
                           ": stamps must increase (got " + std::to_string(s.t_s) + " after " +
                           std::to_string(trajectory.back().t_s) + ")");
    }
    trajectory.push_back(s);
  }
  if (trajectory.size() < 2) {
    return Status::Error(path + ": a trajectory needs at least two rows `t,x,y,theta`");
  }
  return trajectory;
}

Status WriteTrajectoryCsv(const std::string& path, const Path& trajectory) {
  std::ostringstream out;
  out << "t,x,y,theta\n" << std::setprecision(17);
  for (const PathSample& s : trajectory) {
    out << s.t_s << ',' << s.x_m << ',' << s.y_m << ',' << s.theta_rad << '\n';
  }
  return WriteFileAtomic(path, out.str());
}

StatusOr<std::string> FileChecksum(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::Error("cannot open " + path);
  uint64_t hash = 1469598103934665603ULL;
  std::vector<char> buffer(1 << 20);
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    const std::streamsize n = in.gcount();
    for (std::streamsize i = 0; i < n; ++i) {
      hash ^= static_cast<uint8_t>(buffer[i]);
      hash *= 1099511628211ULL;
    }
  }
  std::ostringstream hex;
  hex << std::hex << std::setw(16) << std::setfill('0') << hash;
  return hex.str();
}

}  // namespace roughlabel::io
