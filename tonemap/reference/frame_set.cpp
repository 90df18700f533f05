#include "tonemap/frame_set.hpp"

#include <limits>
#include <string>

#include "tonemap/text_values.hpp"

namespace tonemap {

namespace {

const std::string kExpected(FrameSet::kSyntax);

[[noreturn]] void fail(const std::string& reason) {
  throw ParameterError(reason + "; expected " + kExpected);
}

long long frame_number(std::string_view text) {
  if (text.empty() || text.find_first_not_of("0123456789") != std::string_view::npos)
    fail(quoted(text) + " is not a frame number");
  try {
    return parse_integer(text, 0, std::numeric_limits<long long>::max(), kExpected);
  } catch (const ParameterError&) {
    fail("frame " + quoted(text) + " is too large");
  }
}

}  // namespace

FrameSet FrameSet::parse(std::string_view text) {
  if (text == "all") return all();
  if (text.empty()) fail("is empty");
  if (text.find_first_of(" \t\n\v\f\r") != std::string_view::npos) fail("contains white space");
  std::vector<std::pair<long long, long long>> ranges;
  size_t start = 0;
  while (true) {
    const size_t comma = text.find(',', start);
    const std::string_view item = text.substr(start, comma - start);
    if (item.empty()) fail("has an empty item");
    const size_t dash = item.find('-');
    const long long first = frame_number(item.substr(0, dash));
    long long last = first;
    if (dash != std::string_view::npos) {
      const std::string_view rest = item.substr(dash + 1);
      last = rest.empty() ? -1 : frame_number(rest);
      if (last >= 0 && last < first) fail("the range " + quoted(item) + " ends before it starts");
    }
    ranges.emplace_back(first, last);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return FrameSet(std::move(ranges));
}

bool FrameSet::contains(long long frame) const {
  for (const auto& [first, last] : ranges_) {
    if (frame >= first && (last < 0 || frame <= last)) return true;
  }
  return false;
}

}  // namespace tonemap
