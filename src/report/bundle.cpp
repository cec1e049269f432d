#include "cmpcc/report/bundle.hpp"

#include <stdexcept>

#include "bundle_data.hpp"

namespace cmpcc::report {

namespace {

std::string join(const char* const* chunks, std::size_t size) {
  std::string text;
  text.reserve(size);
  for (; *chunks != nullptr; ++chunks) text += *chunks;
  if (text.size() != size) {
    throw std::logic_error("embedded report bundle is corrupt: " + std::to_string(text.size()) +
                           " bytes instead of " + std::to_string(size));
  }
  return text;
}

}  // namespace

bool embeddedBundleAvailable() { return detail::kBundleBuilt; }

const Bundle& embeddedBundle() {
  if (!detail::kBundleBuilt) {
    throw std::runtime_error(
        "report bundle not built: run scripts/setup.sh (it runs `npm ci && npm run build` in "
        "report/), then rebuild "
        "cmpcc");
  }
  static const Bundle bundle{join(detail::kScriptChunks, detail::kScriptSize),
                             join(detail::kStyleChunks, detail::kStyleSize)};
  return bundle;
}

}  // namespace cmpcc::report
