#include "c2c/io/write_ply.h"

#include <bit>
#include <cmath>
#include <cstring>
#include <iomanip>
#include <sstream>

#include "c2c/io/atomic_file.h"

namespace c2c::io {

namespace {

bool all_integers(const std::vector<double>& v) {
  for (double x : v)
    if (!(x == std::floor(x) && x >= -2147483648.0 && x <= 2147483647.0)) return false;
  return true;
}

class Out {
 public:
  Out(std::ostream& os, PlyEncoding enc) : os_(os), enc_(enc) {
    buf_.reserve(1 << 16);
    os_ << std::setprecision(17);
  }
  ~Out() { flush(); }
  template <typename T>
  void put(T v) {
    if (enc_ == PlyEncoding::kAscii) {
      if (!first_) os_ << ' ';
      first_ = false;
      if constexpr (sizeof(T) == 1)
        os_ << static_cast<int>(v);
      else
        os_ << v;
      return;
    }
    if (enc_ == PlyEncoding::kBinaryBigEndian) {
      if constexpr (sizeof(T) == 4)
        v = std::bit_cast<T>(__builtin_bswap32(std::bit_cast<std::uint32_t>(v)));
      if constexpr (sizeof(T) == 8)
        v = std::bit_cast<T>(__builtin_bswap64(std::bit_cast<std::uint64_t>(v)));
    }
    const char* p = reinterpret_cast<const char*>(&v);
    buf_.insert(buf_.end(), p, p + sizeof(T));
    if (buf_.size() > (1 << 16) - 16) flush();
  }
  void end_element() {
    if (enc_ == PlyEncoding::kAscii) {
      os_ << '\n';
      first_ = true;
    }
  }
  void flush() {
    os_.write(buf_.data(), static_cast<std::streamsize>(buf_.size()));
    buf_.clear();
  }

 private:
  std::ostream& os_;
  PlyEncoding enc_;
  std::vector<char> buf_;
  bool first_ = true;
};

}  // namespace

void write_ply(const std::filesystem::path& path, const PointCloud& cloud, PlyEncoding encoding) {
  cloud.check_consistent();
  AtomicFile file(path);
  std::ostream& os = file.stream();
  std::vector<std::pair<const std::vector<double>*, bool>> attrs;  // values, written as int
  os << "ply\nformat "
     << (encoding == PlyEncoding::kAscii             ? "ascii"
         : encoding == PlyEncoding::kBinaryBigEndian ? "binary_big_endian"
                                                     : "binary_little_endian")
     << " 1.0\ncomment written by cloud2cad\n";
  if (cloud.grid)
    os << "obj_info num_cols " << cloud.grid->width << "\nobj_info num_rows " << cloud.grid->height
       << "\n";
  if (cloud.sensor_origin) {
    const std::streamsize precision = os.precision(17);
    os << "obj_info sensor_origin " << cloud.sensor_origin->x() << ' ' << cloud.sensor_origin->y()
       << ' ' << cloud.sensor_origin->z() << '\n';
    os.precision(precision);
  }
  os << "element vertex " << cloud.size()
     << "\nproperty double x\nproperty double y\nproperty double z\n";
  if (cloud.has_normals()) os << "property float nx\nproperty float ny\nproperty float nz\n";
  if (cloud.has_colors()) os << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  if (cloud.has_intensities()) os << "property float intensity\n";
  for (const auto& [name, values] : cloud.attributes) {
    const bool as_int = all_integers(values);
    os << "property " << (as_int ? "int " : "double ") << name << "\n";
    attrs.emplace_back(&values, as_int);
  }
  if (cloud.is_mesh())
    os << "element face " << cloud.triangles.size() << "\nproperty list uchar int vertex_indices\n";
  const std::int64_t cells = cloud.grid ? std::int64_t{cloud.grid->width} * cloud.grid->height : 0;
  if (cloud.grid)
    os << "element range_grid " << cells << "\nproperty list uchar int vertex_indices\n";
  os << "end_header\n";

  Out out(os, encoding);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    for (int k = 0; k < 3; ++k) out.put(cloud.positions[i][k]);
    if (cloud.has_normals())
      for (int k = 0; k < 3; ++k) out.put(static_cast<float>(cloud.normals[i][k]));
    if (cloud.has_colors())
      for (int k = 0; k < 3; ++k) out.put(cloud.colors[i][k]);
    if (cloud.has_intensities()) out.put(cloud.intensities[i]);
    for (const auto& [values, as_int] : attrs) {
      if (as_int)
        out.put(static_cast<std::int32_t>((*values)[i]));
      else
        out.put((*values)[i]);
    }
    out.end_element();
  }
  for (const Triangle& t : cloud.triangles) {
    out.put(std::uint8_t{3});
    for (PointId v : t) out.put(static_cast<std::int32_t>(v));
    out.end_element();
  }
  if (cloud.grid) {
    std::vector<PointId> at(static_cast<std::size_t>(cells), -1);
    for (std::size_t i = 0; i < cloud.size(); ++i)
      at[cloud.grid->pixel[i]] = static_cast<PointId>(i);
    for (PointId v : at) {
      out.put(static_cast<std::uint8_t>(v >= 0 ? 1 : 0));
      if (v >= 0) out.put(static_cast<std::int32_t>(v));
      out.end_element();
    }
  }
  out.flush();
  file.commit();
}

}  // namespace c2c::io
