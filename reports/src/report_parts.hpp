#pragma once
// What the report's sections share: HTML escaping, the figure collector, row sampling, verdict badges.

#include "svg_writer.hpp"

#include "certnav/lib/atomic_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace certnav::report_parts {

namespace fs = std::filesystem;

inline std::string html(const std::string& text) { return SvgWriter::escape(text); }

// Collects figures: each is written to OUT/figures/NAME.svg and embedded in the page.
class Figures {
 public:
  explicit Figures(fs::path dir) : dir_(std::move(dir)) { fs::create_directories(dir_); }
  std::string add(const std::string& name, const std::string& svg, const std::string& caption) {
    write_file_atomically(dir_ / (name + ".svg"), svg);
    ++count_;
    // (the picture links to its vector file: opened alone, a browser zooms it without end, which a big map's
    // labels and escapes ask for)
    return fmt::format(R"(<figure><a href="figures/{2}.svg"><img class="figure" alt="{0}" )"
                       R"(src="data:image/svg+xml;base64,{1}"></a><figcaption>{0} )"
                       R"((<a href="figures/{2}.svg">{2}.svg</a>: open it to zoom)</figcaption></figure>)",
                       html(caption), SvgWriter::base64(svg), html(name));
  }
  [[nodiscard]] std::size_t count() const { return count_; }

 private:
  fs::path dir_;
  std::size_t count_ = 0;
};

// Every k-th row so a plot has at most `limit` points (the last row always kept).
inline std::vector<std::size_t> sample_rows(std::size_t rows, std::size_t limit) {
  std::vector<std::size_t> out;
  if (rows == 0) return out;
  const std::size_t step = std::max<std::size_t>(1, rows / limit);
  for (std::size_t k = 0; k < rows; k += step) out.push_back(k);
  if (out.back() != rows - 1) out.push_back(rows - 1);
  return out;
}

inline std::string verdict_badge(bool ok, const std::string& yes, const std::string& no) {
  return fmt::format(R"(<span class="badge {}">{}</span>)", ok ? "ok" : "bad", html(ok ? yes : no));
}

/// \brief What one section contributes to the page-level verdict at the top.
struct SectionVerdict {
  bool holds = false;  ///< recomputed and holding (a run: every claim of certnav check and status success)
  std::string
      line;  ///< one line for the verdict list, e.g. "run a/b: status deadlock; every claim recomputed and holds"
  bool claims_hold = false;  ///< a run: every claim of certnav check recomputed and holding, whatever the status
  bool neutral = false;      ///< shown for information, with no badge, and not counted in the page's verdict
};

struct Section {
  std::string html;
  SectionVerdict verdict;
};

/// \brief The section of one run directory (run_section.cpp).
Section run_section(const fs::path& dir, std::size_t index, Figures& figures,
                    const std::function<void(const std::string&)>& say);

/// \brief The section of a falsification directory (falsify.json; falsify_section.cpp), without its
/// worst run's section (the caller adds run_section of DIR/worst).
Section falsify_section(const fs::path& dir, std::size_t index, Figures& figures);

/// \brief The glossary of the symbols and columns the run sections use (once per page).
std::string glossary();

}  // namespace certnav::report_parts
