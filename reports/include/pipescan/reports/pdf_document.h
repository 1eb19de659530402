#pragma once
// A flowing A4 PDF built with Qt's PDF writer: headings, paragraphs, tables (the header row repeats
// on each page a table spans), images and charts with numbered captions, page numbers in the footer.
// Content flows down the page and breaks to a new page where it does not fit. Needs a
// QGuiApplication (the offscreen platform is enough); not thread-safe.
#include <QImage>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "pipescan/io/io_error.h"
#include "pipescan/viz/plot.h"

namespace pipescan::reports {

struct PdfDocumentOptions {
  std::string title;                 // PDF metadata and the running footer
  int resolution_dpi = 150;          // device resolution; charts render at this resolution
  double margin_mm = 15.0;
  int body_font_pt = 10;
};

class PdfDocument {
 public:
  // Opens the file for writing; a failure is reported by finish().
  PdfDocument(const std::filesystem::path& file, const PdfDocumentOptions& options);
  ~PdfDocument();

  void heading(const std::string& text, int level = 1);  // level 1 or 2
  void paragraph(const std::string& text);
  // A table; widths are fractions of the text width (empty = equal columns).
  void table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows,
             const std::vector<double>& widths = {});
  // An image scaled to width_fraction of the text width, with "Figure n: caption" under it.
  void image(const QImage& image, const std::string& caption, double width_fraction = 1.0);
  // A chart drawn as vectors at the given aspect (height / width), with its caption.
  void chart(const viz::Plot& plot, const std::string& caption, double aspect = 0.5);
  void page_break();
  int pages() const;
  // Ends the document and flushes the file.
  io::Result<void> finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pipescan::reports
