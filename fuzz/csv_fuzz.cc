// Fuzzes the CSV readers: the first byte picks trajectory CSV (io/files.h) or frames.csv
// (io/label_layout.h), the rest is the file's text.
#include <cstddef>
#include <cstdint>
#include <string>

#include "roughlabel/io/files.h"
#include "roughlabel/io/label_layout.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  if (data[0] % 2 == 0) {
    (void)roughlabel::io::ParseTrajectoryCsv(text, "path.csv");
  } else {
    const auto table = roughlabel::io::ParseFramesCsv(text, "frames.csv");
    if (table.ok()) (void)roughlabel::io::FormatFramesCsv(table->rows, table->has_p2p);
  }
  return 0;
}
