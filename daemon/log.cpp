#include "daemon/log.hpp"

#include <unistd.h>

#include <string>

#include "base/text.hpp"

namespace shadescan {

void log(LogLevel level, std::string_view message) {
  std::string line = "<" + std::to_string(static_cast<int>(level)) + ">";
  line += printable(message);  // one message is one line, at the level given here
  line += '\n';
  std::size_t done = 0;
  while (done < line.size()) {
    const ssize_t n = ::write(STDERR_FILENO, line.data() + done, line.size() - done);
    if (n <= 0) return;  // nowhere left to complain to
    done += static_cast<std::size_t>(n);
  }
}

}  // namespace shadescan
