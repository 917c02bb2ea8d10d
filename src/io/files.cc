#include "roughlabel/io/files.h"

#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "image_codecs.h"
#include "image_header.h"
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
    // The message first: removing the temp file reuses (and clears) `ec`.
    const std::string why = ec.message();
    fs::remove(temp, ec);
    return Status::Error("cannot move " + temp + " to " + path + ": " + why);
  }
  return Status::Ok();
}

// The comma-separated fields of one line, surrounding blanks removed.
std::vector<std::string> SplitFields(const std::string& line) {
  std::vector<std::string> fields;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    std::string f =
        line.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const size_t a = f.find_first_not_of(" \t");
    const size_t b = f.find_last_not_of(" \t");
    fields.push_back(a == std::string::npos ? "" : f.substr(a, b - a + 1));
    if (comma == std::string::npos) return fields;
    start = comma + 1;
  }
}

// A whole field as a finite double (no trailing characters, no nan/inf).
bool ParseFiniteNumber(const std::string& field, double* out) {
  if (field.empty()) return false;
  char* end = nullptr;
  *out = std::strtod(field.c_str(), &end);
  return *end == '\0' && std::isfinite(*out);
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
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    return Status::Error(path + " is a directory, not a file; give the path of a file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const std::string why = std::strerror(errno);
    return Status::Error("cannot open " + path + ": " + why +
                         " (does it exist and is it readable?)");
  }
  // A regular file is read in one piece into a string of its size (a stringstream grows by
  // doubling and copies once more at the end: three copies of a 7 MB cloud); a pipe or a
  // file that grows while read falls back to reading the rest in chunks.
  std::string bytes;
  const auto size = fs::is_regular_file(path, ec) ? fs::file_size(path, ec) : 0;
  if (!ec && size > 0) {
    bytes.resize(size);
    in.read(bytes.data(), static_cast<std::streamsize>(size));
    bytes.resize(static_cast<size_t>(in.gcount()));
  }
  if (!in.bad() && !in.eof()) {
    char chunk[1 << 16];
    while (in.read(chunk, sizeof(chunk)) || in.gcount() > 0) {
      bytes.append(chunk, static_cast<size_t>(in.gcount()));
    }
  }
  if (in.bad()) {
    const std::string why = std::strerror(errno);
    return Status::Error("error reading " + path + ": " + why);
  }
  return bytes;
}

Status WriteFileAtomic(const std::string& path, const std::string& contents) {
  return WriteFileAtomic(path, std::vector<std::string_view>{contents});
}

Status WriteFileAtomic(const std::string& path, const std::vector<std::string_view>& pieces) {
  const std::string temp = TempName(path);
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out) {
      const std::string why = std::strerror(errno);  // saved before anything else runs
      return Status::Error("cannot write " + path + ": " + why + " (does the directory exist?)");
    }
    for (const std::string_view piece : pieces) {
      if (!out.write(piece.data(), static_cast<std::streamsize>(piece.size()))) break;
    }
    out.flush();
    if (!out) {
      const std::string why = std::strerror(errno);  // saved before remove() can change errno
      std::remove(temp.c_str());
      return Status::Error("error writing " + path + ": " + why + " (disk full?)");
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
    ROUGHLABEL_ASSIGN_OR_RETURN(const bool encoded, internal::ImEncode(ext, to_encode, p, &bytes));
    if (!encoded) return Status::Error("cannot encode image for " + path);
  } catch (const cv::Exception& e) {
    return Status::Error("cannot encode image for " + path + ": " + e.what());
  }
  return WriteFileAtomic(path, std::string(bytes.begin(), bytes.end()));
}

StatusOr<cv::Mat> ReadImage(const std::string& path) {
  if (!FileExists(path)) return Status::Error("image " + path + " does not exist");
  ROUGHLABEL_ASSIGN_OR_RETURN(const std::string bytes, ReadFile(path));
  if (bytes.size() > static_cast<size_t>(INT32_MAX)) {
    return Status::Error("image " + path + " is larger than 2 GB; refusing to decode it");
  }
  const auto* data = reinterpret_cast<const uint8_t*>(bytes.data());
  ROUGHLABEL_RETURN_IF_ERROR(
      internal::CheckEncodedImage(data, bytes.size(), "png,jpeg,tiff", "image " + path));
  cv::Mat image;
  try {
    ROUGHLABEL_ASSIGN_OR_RETURN(
        image, internal::ImDecode(
                   cv::Mat(1, static_cast<int>(bytes.size()), CV_8UC1, const_cast<uint8_t*>(data)),
                   cv::IMREAD_UNCHANGED));
  } catch (const cv::Exception& e) {
    return Status::Error("cannot decode image " + path + " (corrupt?): " + e.what());
  }
  if (image.empty()) return Status::Error("cannot decode image " + path + " (corrupt?)");
  if (image.channels() == 3) cv::cvtColor(image, image, cv::COLOR_BGR2RGB);
  if (image.channels() == 4) cv::cvtColor(image, image, cv::COLOR_BGRA2RGB);
  return image;
}

StatusOr<std::vector<std::string>> ListFiles(const std::string& dir, const std::string& suffix) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return Status::Error(dir + " is not a directory");
  std::vector<std::string> names;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const fs::directory_entry& entry = *it;
    std::error_code type_ec;
    if (!entry.is_regular_file(type_ec)) continue;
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

StatusOr<Path> ParseTrajectoryCsv(const std::string& text, const std::string& source) {
  std::istringstream lines(text);
  std::string line;
  Path trajectory;
  int64_t line_number = 0;
  while (std::getline(lines, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    if (line_number == 1 && std::isalpha(static_cast<unsigned char>(line[0]))) continue;  // header
    const std::string where = source + ":" + std::to_string(line_number);
    const std::string shown = line.size() > 80 ? line.substr(0, 80) + "..." : line;
    const std::vector<std::string> fields = SplitFields(line);
    if (fields.size() != 4) {
      return Status::Error(where + ": expected 4 columns `t,x,y,theta`, got " +
                           std::to_string(fields.size()) + " in '" + shown + "'");
    }
    double v[4];
    for (int k = 0; k < 4; ++k) {
      if (!ParseFiniteNumber(fields[k], &v[k])) {
        return Status::Error(where + ": column " + std::to_string(k + 1) + " of `t,x,y,theta` '" +
                             fields[k] + "' is not a finite number");
      }
    }
    const PathSample s{v[0], v[1], v[2], v[3]};
    if (!trajectory.empty() && s.t_s <= trajectory.back().t_s) {
      return Status::Error(where + ": stamps must increase (got " + std::to_string(s.t_s) +
                           " after " + std::to_string(trajectory.back().t_s) + ")");
    }
    trajectory.push_back(s);
  }
  if (trajectory.size() < 2) {
    return Status::Error(source + ": a trajectory needs at least two rows `t,x,y,theta`");
  }
  return trajectory;
}

StatusOr<Path> ReadTrajectoryCsv(const std::string& path) {
  ROUGHLABEL_ASSIGN_OR_RETURN(const std::string text, ReadFile(path));
  return ParseTrajectoryCsv(text, path);
}

Status WriteTrajectoryCsv(const std::string& path, const Path& trajectory) {
  std::ostringstream out;
  out << "t,x,y,theta\n" << std::setprecision(17);
  for (const PathSample& s : trajectory) {
    out << s.t_s << ',' << s.x_m << ',' << s.y_m << ',' << s.theta_rad << '\n';
  }
  return WriteFileAtomic(path, out.str());
}

namespace {

constexpr uint64_t kFnvOffset = 1469598103934665603ULL;

uint64_t FnvMix(uint64_t hash, const char* data, size_t n) {
  for (size_t i = 0; i < n; ++i) {
    hash ^= static_cast<uint8_t>(data[i]);
    hash *= 1099511628211ULL;
  }
  return hash;
}

std::string Hex16(uint64_t hash) {
  std::ostringstream hex;
  hex << std::hex << std::setw(16) << std::setfill('0') << hash;
  return hex.str();
}

}  // namespace

StatusOr<std::string> FileChecksum(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const std::string why = std::strerror(errno);
    return Status::Error("cannot open " + path + ": " + why);
  }
  uint64_t hash = kFnvOffset;
  std::vector<char> buffer(1 << 20);
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    hash = FnvMix(hash, buffer.data(), static_cast<size_t>(in.gcount()));
  }
  return Hex16(hash);
}

bool ProcessRuns(long pid) {
  if (pid <= 0) return false;
  if (kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) return false;
  const auto stat = ReadFile("/proc/" + std::to_string(pid) + "/stat");
  if (!stat.ok()) return true;  // no /proc: trust kill()
  const size_t paren = stat->rfind(')');
  return paren == std::string::npos || paren + 2 >= stat->size() || (*stat)[paren + 2] != 'Z';
}

std::string TextChecksum(const std::string& bytes) {
  return Hex16(FnvMix(kFnvOffset, bytes.data(), bytes.size()));
}

}  // namespace roughlabel::io
