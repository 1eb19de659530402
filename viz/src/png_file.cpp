#include "pipescan/viz/png_file.h"

#include <QBuffer>
#include <QByteArray>
#include <string_view>

#include "pipescan/io/output/output_file.h"

namespace pipescan::viz {

io::Result<void> write_png(const QImage& image, const std::filesystem::path& file) {
  QByteArray bytes;
  QBuffer buffer(&bytes);
  buffer.open(QIODevice::WriteOnly);
  if (image.isNull() || !image.save(&buffer, "PNG"))
    return tl::unexpected(io::file_error(file, "png", "cannot encode the image"));
  return io::write_file(file, std::string_view(bytes.constData(), static_cast<std::size_t>(bytes.size())));
}

}  // namespace pipescan::viz
