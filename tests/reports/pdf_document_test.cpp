#include "pipescan/reports/pdf_document.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "headless_gui.h"

namespace pipescan::reports {
namespace {

std::string pdftotext(const std::filesystem::path& pdf) {
  std::string out;
  FILE* pipe = popen(("pdftotext -layout '" + pdf.string() + "' - 2>/dev/null").c_str(), "r");
  char buffer[4096];
  while (std::size_t n = fread(buffer, 1, sizeof buffer, pipe)) out.append(buffer, n);
  pclose(pipe);
  return out;
}

int pdf_pages(const std::filesystem::path& pdf) {
  FILE* pipe = popen(("pdfinfo '" + pdf.string() + "' 2>/dev/null").c_str(), "r");
  char buffer[4096];
  std::string out;
  while (std::size_t n = fread(buffer, 1, sizeof buffer, pipe)) out.append(buffer, n);
  pclose(pipe);
  const auto at = out.find("Pages:");
  return at == std::string::npos ? -1 : std::stoi(out.substr(at + 6));
}

TEST(PdfDocument, WritesTextTablesAndChartsThatPdftotextFinds) {
  test::ensure_headless_gui();
  const auto file = std::filesystem::temp_directory_path() / "pipescan_pdf_document_test.pdf";
  PdfDocument doc(file, {"Test report", 100, 15.0, 10});
  doc.heading("Inspection of pipe P-17");
  doc.paragraph("A paragraph that explains the report.");
  std::vector<std::vector<std::string>> rows;
  for (int i = 0; i < 120; ++i) rows.push_back({"DFE", std::to_string(i), "12.5 %"});
  doc.table({"code", "station", "ovality"}, rows);
  viz::PlotOptions o;
  o.title = "A chart";
  viz::Plot plot(o);
  plot.add_series({"s", {0, 1, 2}, {0, 1, 0}});
  doc.chart(plot, "the chart caption");
  ASSERT_TRUE(doc.finish());
  const std::string text = pdftotext(file);
  EXPECT_NE(text.find("Inspection of pipe P-17"), std::string::npos);
  EXPECT_NE(text.find("DFE"), std::string::npos);
  EXPECT_NE(text.find("119"), std::string::npos);  // the last row, on a later page
  EXPECT_NE(text.find("Figure 1: the chart caption"), std::string::npos);
  // 120 rows do not fit one A4 page: the table spans pages, and the header repeats.
  EXPECT_GE(pdf_pages(file), 3);
  std::size_t headers = 0;
  for (std::size_t at = text.find("ovality"); at != std::string::npos; at = text.find("ovality", at + 1)) ++headers;
  EXPECT_GE(headers, 2u);
}

}  // namespace
}  // namespace pipescan::reports
