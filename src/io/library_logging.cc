#include "roughlabel/io/library_logging.h"

#include <console_bridge/console.h>

#include <opencv2/core/utils/logger.hpp>

namespace roughlabel::io {

void SetLibraryLogging(bool verbose) {
  console_bridge::setLogLevel(verbose ? console_bridge::CONSOLE_BRIDGE_LOG_WARN
                                      : console_bridge::CONSOLE_BRIDGE_LOG_NONE);
  cv::utils::logging::setLogLevel(verbose ? cv::utils::logging::LOG_LEVEL_INFO
                                          : cv::utils::logging::LOG_LEVEL_SILENT);
}

}  // namespace roughlabel::io
