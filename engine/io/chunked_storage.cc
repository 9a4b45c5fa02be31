#include "engine/io/chunked_storage.h"

#include <algorithm>

#include "engine/io/hdf5_access.h"

namespace buckle::io::h5 {

namespace {

// Chunks each dataset's cache holds, and its hash table slots (a prime well above that, so
// that the chunks in flight, consecutive ones, never share a slot).
constexpr std::size_t kCachedChunks = 4;
constexpr std::size_t kCacheSlots = 67;
// Bytes read at a time by read_every_element() from a contiguous dataset.
constexpr hsize_t kReadBlockBytes = 1 << 20;

}  // namespace

std::vector<hsize_t> chunk_extents(const std::vector<hsize_t>& dims, std::size_t element_bytes) {
  if (dims.empty() || std::any_of(dims.begin(), dims.end(), [](hsize_t d) { return d == 0; })) return {};
  hsize_t row_bytes = std::max<std::size_t>(element_bytes, 1);
  for (std::size_t k = 1; k < dims.size(); ++k) row_bytes *= dims[k];
  const hsize_t max_rows = std::max<hsize_t>(1, kChunkBytes / row_bytes);
  const hsize_t chunks = (dims[0] + max_rows - 1) / max_rows;
  std::vector<hsize_t> chunk = dims;
  chunk[0] = (dims[0] + chunks - 1) / chunks;
  return chunk;
}

void set_checksummed_layout(H5::DSetCreatPropList& plist, const std::vector<hsize_t>& dims,
                            std::size_t element_bytes) {
  const std::vector<hsize_t> chunk = chunk_extents(dims, element_bytes);
  if (chunk.empty()) {
    plist.setLayout(H5D_CONTIGUOUS);
    return;
  }
  plist.setChunk(static_cast<int>(chunk.size()), chunk.data());
  plist.setFletcher32();
}

void set_chunk_index(H5::FileCreatPropList& creation) { creation.setIstorek(kChunkIndexK); }

void set_chunk_placement(H5::FileAccPropList& access) { access.setAlignment(kAlignedBytes, kPageBytes); }

void set_chunk_cache(H5::FileAccPropList& access) {
  access.setCache(0, kCacheSlots, kCachedChunks * kChunkBytes, 0.75);
}

bool has_checksum(const H5::DataSet& dataset) {
  const H5::DSetCreatPropList plist = dataset.getCreatePlist();
  for (int k = 0; k < plist.getNfilters(); ++k) {
    unsigned flags = 0, config = 0;
    std::size_t n_values = 0;
    char name[64];
    if (plist.getFilter(k, flags, n_values, nullptr, sizeof name, name, config) == H5Z_FILTER_FLETCHER32) return true;
  }
  return false;
}

std::string chunk_index_problem(const H5::DataSet& dataset) {
  if (!has_checksum(dataset)) return "";
  const H5::DSetCreatPropList plist = dataset.getCreatePlist();
  const std::vector<hsize_t> dims = extents(dataset);
  if (dims.empty() || plist.getLayout() != H5D_CHUNKED) return "";
  std::vector<hsize_t> chunk(dims.size(), 0);
  plist.getChunk(static_cast<int>(chunk.size()), chunk.data());
  hsize_t chunk_bytes = dataset.getDataType().getSize();
  for (std::size_t k = 1; k < dims.size(); ++k) {
    if (chunk[k] != dims[k])
      return "chunk extent " + std::to_string(chunk[k]) + " of axis " + std::to_string(k) + " is not the axis' " +
             std::to_string(dims[k]) + " (the file is corrupt)";
    chunk_bytes *= chunk[k];
  }
  if (chunk[0] == 0) return "chunk extent 0 (the file is corrupt)";
  chunk_bytes *= chunk[0];
  const hsize_t chunks = (dims[0] + chunk[0] - 1) / chunk[0];
  hsize_t stored = 0;
  const H5::DataSpace space = dataset.getSpace();
  if (H5Dget_num_chunks(dataset.getId(), space.getId(), &stored) < 0 || stored != chunks)
    return "the chunk index lists " + std::to_string(stored) + " chunks, " + std::to_string(chunks) + " chunks of " +
           std::to_string(chunk[0]) + " rows make the dataset (the file is corrupt)";
  std::vector<hsize_t> at(dims.size(), 0);
  for (hsize_t c = 0; c < chunks; ++c) {
    at[0] = c * chunk[0];
    unsigned mask = 0;
    haddr_t address = HADDR_UNDEF;
    hsize_t size = 0;
    const std::string rows = "rows " + std::to_string(at[0]) + " .. " + std::to_string(std::min(at[0] + chunk[0], dims[0]) - 1);
    if (H5Dget_chunk_info_by_coord(dataset.getId(), at.data(), &mask, &address, &size) < 0 || address == HADDR_UNDEF)
      return "the chunk of " + rows + " is missing from the chunk index (the file is corrupt)";
    if (mask != 0) return "the chunk of " + rows + " is marked as stored without its checksum (the file is corrupt)";
    if (size != chunk_bytes + 4)
      return "the chunk of " + rows + " is stored in " + std::to_string(size) + " bytes, not its " +
             std::to_string(chunk_bytes) + " bytes and checksum (the file is corrupt)";
  }
  return "";
}

StoredDataRead read_every_element(const H5::DataSet& dataset) {
  StoredDataRead r;
  try {
    const H5::DataType type = dataset.getDataType();
    const std::vector<hsize_t> dims = extents(dataset);
    hsize_t row_bytes = type.getSize();
    for (std::size_t k = 1; k < dims.size(); ++k) row_bytes *= dims[k];
    const hsize_t rows = dims.empty() ? 1 : dims[0];
    if (row_bytes == 0 || rows == 0) return r;
    // A chunk at a time where chunked, so that a failed block is one chunk.
    const H5::DSetCreatPropList plist = dataset.getCreatePlist();
    std::vector<hsize_t> chunk(dims.size(), 0);
    const bool chunked = !dims.empty() && plist.getLayout() == H5D_CHUNKED;
    if (chunked) plist.getChunk(static_cast<int>(chunk.size()), chunk.data());
    const hsize_t block = chunked && chunk[0] > 0 ? chunk[0] : std::max<hsize_t>(1, kReadBlockBytes / row_bytes);
    std::vector<char> buffer(static_cast<std::size_t>(std::min(block, rows) * row_bytes));
    for (hsize_t first = 0; first < rows; first += block) {
      const hsize_t count = std::min(block, rows - first);
      r.first_row = first;
      r.last_row = first + count - 1;
      read_rows(dataset, first, count, type, buffer.data());
    }
  } catch (const H5::Exception& e) {
    r.ok = false;
    r.checksum_mismatch = last_error_was_checksum();
    const std::string text = last_error_text();
    r.detail = text.empty() ? e.getDetailMsg() : text;
  }
  return r;
}

}  // namespace buckle::io::h5
