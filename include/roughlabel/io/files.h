// Atomic output files: every writer here writes "<path>.tmp.<pid>" then renames it, so a
// reader never sees a half-written file (SPEC §10).
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "roughlabel/core/sensor_data.h"
#include "roughlabel/core/status.h"

namespace roughlabel::io {

Status MakeDirectories(const std::string& path);
bool FileExists(const std::string& path);
StatusOr<std::string> ReadFile(const std::string& path);
Status WriteFileAtomic(const std::string& path, const std::string& contents);
// The pieces one after the other, as one file (no joined copy of a large text in memory).
Status WriteFileAtomic(const std::string& path, const std::vector<std::string_view>& pieces);
// Encodes by extension (.png, .jpg, .tiff; float TIFFs stay float) and writes atomically.
// PNG/TIFF output is deterministic: the same image gives the same bytes.
Status WriteImageAtomic(const std::string& path, const cv::Mat& image,
                        const std::vector<int>& params = {});
// Reads a PNG/TIFF/JPEG unchanged (IMREAD_UNCHANGED); an error naming the file otherwise.
StatusOr<cv::Mat> ReadImage(const std::string& path);
// Files in `dir` (not recursive) whose names end in `suffix`, sorted by name.
StatusOr<std::vector<std::string>> ListFiles(const std::string& dir, const std::string& suffix);

// Trajectory CSV `t,x,y,theta` (SPEC §4), header line optional on read, written with one.
// Every value must be a finite number, exactly four columns a row, stamps increasing; errors
// name the file (`source`) and line.
StatusOr<Path> ReadTrajectoryCsv(const std::string& path);
StatusOr<Path> ParseTrajectoryCsv(const std::string& text, const std::string& source);
Status WriteTrajectoryCsv(const std::string& path, const Path& trajectory);

// FNV-1a 64-bit checksum of a file's bytes, as 16 hex digits (for manifests).
StatusOr<std::string> FileChecksum(const std::string& path);
// Whether process `pid` still runs: it exists and is not a zombie (a killed run whose parent
// has not reaped it, e.g. under `timeout -s KILL`, is one). Decides whether a temporary file
// or folder named after a process id belongs to a dead run.
bool ProcessRuns(long pid);

// The same checksum of bytes in memory.
std::string TextChecksum(const std::string& bytes);

}  // namespace roughlabel::io
