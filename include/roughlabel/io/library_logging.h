// Log levels of the libraries behind io (rosbag's console_bridge, pluginlib/class_loader) and
// of OpenCV. Those two write with std::cerr, which apps keep on the real stderr for
// roughlabel's own messages, so they are quietened here; everything else the libraries print
// goes to file descriptor 2, which apps send to /dev/null without --verbose
// (apps/library_noise.h).
#pragma once

namespace roughlabel::io {

// verbose = false: only console_bridge errors and no OpenCV logging; true: their defaults
// (console_bridge warnings and up, OpenCV info and up).
void SetLibraryLogging(bool verbose);

}  // namespace roughlabel::io
