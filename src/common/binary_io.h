#pragma once
// Internal: little-endian binary serialization with bounds-checked reads, for
// the model file. A reader never allocates more than the bytes that remain,
// so a corrupted length field cannot trigger a huge allocation.

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace pcl
{
namespace shape_motif
{
namespace internal
{
/// Thrown by BinaryReader on truncated or inconsistent input; the model
/// loader turns it into a clear error message.
struct FormatError : std::runtime_error
{
  using std::runtime_error::runtime_error;
};

class BinaryWriter
{
public:
  template <typename T>
  void
  write (const T& value)
  {
    static_assert (std::is_trivially_copyable<T>::value, "POD only");
    const auto* p = reinterpret_cast<const char*> (&value);
    buffer_.append (p, sizeof (T));
  }

  template <typename T>
  void
  writeVector (const std::vector<T>& v)
  {
    static_assert (std::is_trivially_copyable<T>::value, "POD only");
    write<std::uint64_t> (v.size ());
    if (!v.empty ())
      buffer_.append (reinterpret_cast<const char*> (v.data ()), v.size () * sizeof (T));
  }

  void
  writeString (const std::string& s)
  {
    write<std::uint64_t> (s.size ());
    buffer_.append (s);
  }

  void
  writeBytes (const std::string& s)
  {
    buffer_.append (s);
  }

  const std::string&
  bytes () const
  {
    return buffer_;
  }

  std::string&
  bytes ()
  {
    return buffer_;
  }

private:
  std::string buffer_;
};

class BinaryReader
{
public:
  BinaryReader (const char* data, std::size_t size) : data_ (data), size_ (size) {}
  explicit BinaryReader (const std::string& s) : BinaryReader (s.data (), s.size ()) {}

  template <typename T>
  T
  read (const char* what)
  {
    static_assert (std::is_trivially_copyable<T>::value, "POD only");
    need (sizeof (T), what);
    T value;
    std::memcpy (&value, data_ + pos_, sizeof (T));
    pos_ += sizeof (T);
    return value;
  }

  /// Reads a length field and checks that \a element_size * length bytes remain.
  std::uint64_t
  readCount (std::size_t element_size, const char* what)
  {
    const auto n = read<std::uint64_t> (what);
    if (element_size > 0 && n > remaining () / element_size)
      throw FormatError (std::string ("corrupt length of ") + what);
    return n;
  }

  template <typename T>
  std::vector<T>
  readVector (const char* what)
  {
    const auto n = readCount (sizeof (T), what);
    std::vector<T> v (static_cast<std::size_t> (n));
    if (n > 0)
    {
      std::memcpy (v.data (), data_ + pos_, static_cast<std::size_t> (n) * sizeof (T));
      pos_ += static_cast<std::size_t> (n) * sizeof (T);
    }
    return v;
  }

  std::string
  readString (const char* what)
  {
    const auto n = readCount (1, what);
    std::string s (data_ + pos_, static_cast<std::size_t> (n));
    pos_ += static_cast<std::size_t> (n);
    return s;
  }

  std::size_t
  remaining () const
  {
    return size_ - pos_;
  }

  std::size_t
  position () const
  {
    return pos_;
  }

private:
  void
  need (std::size_t n, const char* what) const
  {
    if (n > remaining ())
      throw FormatError (std::string ("truncated while reading ") + what);
  }

  const char* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

} // namespace internal
} // namespace shape_motif
} // namespace pcl
