#include "pipescan/reports/pdf_document.h"

#include <QBuffer>
#include <QByteArray>
#include <QDateTime>
#include <QPageLayout>
#include <QPageSize>
#include <QPainter>
#include <QPdfWriter>
#include <QTextOption>
#include <algorithm>
#include <cstdlib>
#include <string_view>

#include "pipescan/io/output/output_file.h"

namespace pipescan::reports {
namespace {

constexpr double kMmPerInch = 25.4;
constexpr double kPointsPerInch = 72.0;
constexpr double kCellPaddingPt = 3.0;
constexpr double kParagraphGapPt = 6.0;
constexpr std::string_view kCreationDateKey = "/CreationDate (D:";

// With SOURCE_DATE_EPOCH set, Qt's creation date (the run's clock) becomes that time, so equal
// inputs give equal bytes. The new date keeps the old one's length: the xref offsets stay valid.
void apply_source_date(QByteArray& pdf) {
  const char* epoch = std::getenv("SOURCE_DATE_EPOCH");
  if (!epoch || !*epoch) return;
  char* end = nullptr;
  const long long seconds = std::strtoll(epoch, &end, 10);
  if (*end != '\0') return;
  const qsizetype at = pdf.indexOf(kCreationDateKey.data());
  if (at < 0) return;
  const qsizetype first = at + static_cast<qsizetype>(kCreationDateKey.size());
  const qsizetype close = pdf.indexOf(')', first);
  if (close < 0) return;
  QByteArray date = QDateTime::fromSecsSinceEpoch(seconds, Qt::UTC).toString("yyyyMMddHHmmss").toLatin1();
  const qsizetype zone = (close - first) - date.size();  // Qt wrote "Z" or "+HH'mm'"
  date += zone == 1 ? QByteArray("Z") : QByteArray("+00'00'").left(zone);
  if (date.size() == close - first) pdf.replace(first, date.size(), date);
}

}  // namespace

struct PdfDocument::Impl {
  std::filesystem::path file;
  QByteArray bytes;  // the PDF is built in memory and written whole through io::OutputFile
  QBuffer buffer{&bytes};
  PdfDocumentOptions options;
  std::unique_ptr<QPdfWriter> writer;
  std::unique_ptr<QPainter> painter;
  double y = 0;  // next free line, device pixels from the top of the text area
  int page = 1;
  int figure = 0;
  bool failed = false;

  double px(double points) const { return points * options.resolution_dpi / kPointsPerInch; }
  double text_width() const { return painter->viewport().width() - 2 * margin(); }
  double margin() const { return options.margin_mm / kMmPerInch * options.resolution_dpi; }
  double bottom() const { return painter->viewport().height() - margin() - px(14); }  // room for the footer

  QFont font(int points_size, bool bold = false) const {
    QFont f("DejaVu Sans");
    f.setPointSizeF(points_size);
    f.setBold(bold);
    return f;
  }

  void footer() {
    painter->setFont(font(options.body_font_pt - 2));
    painter->setPen(QColor(90, 90, 90));
    const QRectF r(margin(), painter->viewport().height() - margin(), text_width(), px(12));
    painter->drawText(r, Qt::AlignLeft | Qt::AlignVCenter, QString::fromStdString(options.title));
    painter->drawText(r, Qt::AlignRight | Qt::AlignVCenter, QString("page %1").arg(page));
    painter->setPen(Qt::black);
  }

  void new_page() {
    footer();
    writer->newPage();
    ++page;
    y = margin();
  }

  void ensure(double height) {
    if (y + height > bottom() && y > margin()) new_page();
  }

  double text_height(const QString& text, const QFont& f, double width) const {
    const QFontMetricsF metrics(f, writer.get());
    return metrics.boundingRect(QRectF(0, 0, width, 1e9), Qt::TextWordWrap, text).height();
  }

  void caption(const std::string& text) {
    const QString c = QString("Figure %1: %2").arg(++figure).arg(QString::fromStdString(text));
    const QFont f = font(options.body_font_pt - 1);
    f.italic();
    const double h = text_height(c, f, text_width());
    painter->setFont(f);
    painter->drawText(QRectF(margin(), y, text_width(), h), Qt::TextWordWrap, c);
    y += h + px(kParagraphGapPt * 2);
  }
};

PdfDocument::PdfDocument(const std::filesystem::path& file, const PdfDocumentOptions& options)
    : impl_(std::make_unique<Impl>()) {
  impl_->file = file;
  impl_->options = options;
  impl_->buffer.open(QIODevice::WriteOnly);
  impl_->writer = std::make_unique<QPdfWriter>(&impl_->buffer);
  impl_->writer->setResolution(options.resolution_dpi);
  impl_->writer->setPageSize(QPageSize(QPageSize::A4));
  impl_->writer->setPageMargins(QMarginsF(0, 0, 0, 0));
  impl_->writer->setTitle(QString::fromStdString(options.title));
  impl_->writer->setCreator("pipescan");
  impl_->painter = std::make_unique<QPainter>();
  impl_->failed = !impl_->painter->begin(impl_->writer.get());
  impl_->y = impl_->failed ? 0 : impl_->margin();
}

PdfDocument::~PdfDocument() {
  if (impl_->painter && impl_->painter->isActive()) impl_->painter->end();
}

void PdfDocument::heading(const std::string& text, int level) {
  if (impl_->failed) return;
  const QFont f =
      impl_->font(level <= 1 ? impl_->options.body_font_pt + 6 : impl_->options.body_font_pt + 2, true);
  const QString t = QString::fromStdString(text);
  const double h = impl_->text_height(t, f, impl_->text_width());
  impl_->ensure(h + impl_->px(40));  // keep a heading with what follows
  impl_->y += impl_->px(level <= 1 ? 4 : 2);
  impl_->painter->setFont(f);
  impl_->painter->drawText(QRectF(impl_->margin(), impl_->y, impl_->text_width(), h), Qt::TextWordWrap, t);
  impl_->y += h + impl_->px(kParagraphGapPt);
}

void PdfDocument::paragraph(const std::string& text) {
  if (impl_->failed) return;
  const QFont f = impl_->font(impl_->options.body_font_pt);
  const QString t = QString::fromStdString(text);
  const double h = impl_->text_height(t, f, impl_->text_width());
  impl_->ensure(h);
  impl_->painter->setFont(f);
  impl_->painter->drawText(QRectF(impl_->margin(), impl_->y, impl_->text_width(), h), Qt::TextWordWrap, t);
  impl_->y += h + impl_->px(kParagraphGapPt);
}

void PdfDocument::table(const std::vector<std::string>& header,
                        const std::vector<std::vector<std::string>>& rows,
                        const std::vector<double>& widths) {
  if (impl_->failed || header.empty()) return;
  const std::size_t n = header.size();
  std::vector<double> w(n, 1.0 / static_cast<double>(n));
  if (widths.size() == n) w = widths;
  const double pad = impl_->px(kCellPaddingPt);
  const QFont body = impl_->font(impl_->options.body_font_pt - 1);
  const QFont bold = impl_->font(impl_->options.body_font_pt - 1, true);
  auto row_height = [&](const std::vector<std::string>& cells, const QFont& f) {
    double h = 0;
    for (std::size_t c = 0; c < n; ++c) {
      const QString t = QString::fromStdString(c < cells.size() ? cells[c] : "");
      h = std::max(h, impl_->text_height(t, f, w[c] * impl_->text_width() - 2 * pad));
    }
    return h + 2 * pad;
  };
  auto draw_row = [&](const std::vector<std::string>& cells, const QFont& f, bool shaded) {
    const double h = row_height(cells, f);
    double x = impl_->margin();
    impl_->painter->setFont(f);
    for (std::size_t c = 0; c < n; ++c) {
      const QRectF cell(x, impl_->y, w[c] * impl_->text_width(), h);
      if (shaded) impl_->painter->fillRect(cell, QColor(230, 236, 245));
      impl_->painter->setPen(QColor(170, 170, 170));
      impl_->painter->drawRect(cell);
      impl_->painter->setPen(Qt::black);
      impl_->painter->drawText(cell.adjusted(pad, pad, -pad, -pad), Qt::TextWordWrap,
                               QString::fromStdString(c < cells.size() ? cells[c] : ""));
      x += cell.width();
    }
    impl_->y += h;
  };
  impl_->ensure(row_height(header, bold) + (rows.empty() ? 0 : row_height(rows[0], body)));
  draw_row(header, bold, true);
  for (const auto& r : rows) {
    const double h = row_height(r, body);
    if (impl_->y + h > impl_->bottom()) {
      impl_->new_page();
      draw_row(header, bold, true);
    }
    draw_row(r, body, false);
  }
  impl_->y += impl_->px(kParagraphGapPt * 2);
}

void PdfDocument::image(const QImage& image, const std::string& caption, double width_fraction) {
  if (impl_->failed || image.isNull()) return;
  const double w = impl_->text_width() * std::clamp(width_fraction, 0.1, 1.0);
  double h = w * image.height() / image.width();
  const double max_h = impl_->bottom() - impl_->margin() - impl_->px(30);
  const double scale = h > max_h ? max_h / h : 1.0;
  h *= scale;
  impl_->ensure(h + impl_->px(30));
  const double x = impl_->margin() + (impl_->text_width() - w * scale) / 2;
  impl_->painter->drawImage(QRectF(x, impl_->y, w * scale, h), image);
  impl_->y += h + impl_->px(4);
  impl_->caption(caption);
}

void PdfDocument::chart(const viz::Plot& plot, const std::string& caption, double aspect) {
  if (impl_->failed) return;
  // Charts are laid out in a 800-px-wide logical frame, scaled to the text width, so their fonts and
  // line widths match the PNG figures.
  constexpr double kLogicalWidth = 800.0;
  const double w = impl_->text_width();
  const double h = w * aspect;
  impl_->ensure(h + impl_->px(30));
  impl_->painter->save();
  impl_->painter->translate(impl_->margin(), impl_->y);
  impl_->painter->scale(w / kLogicalWidth, w / kLogicalWidth);
  plot.render(*impl_->painter, QRectF(0, 0, kLogicalWidth, kLogicalWidth * aspect));
  impl_->painter->restore();
  impl_->y += h + impl_->px(4);
  impl_->caption(caption);
}

void PdfDocument::page_break() {
  if (!impl_->failed) impl_->new_page();
}

int PdfDocument::pages() const { return impl_->page; }

io::Result<void> PdfDocument::finish() {
  if (impl_->failed) return tl::unexpected(io::file_error(impl_->file, "pdf", "Qt could not start the PDF"));
  impl_->footer();
  impl_->painter->end();
  impl_->writer.reset();
  impl_->buffer.close();
  apply_source_date(impl_->bytes);
  return io::write_file(
      impl_->file, std::string_view(impl_->bytes.constData(), static_cast<std::size_t>(impl_->bytes.size())));
}

}  // namespace pipescan::reports
