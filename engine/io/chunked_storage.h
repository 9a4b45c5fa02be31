#pragma once
// How the results file stores its datasets, and how a reader verifies them.
//
// Every dataset with at least one axis and one element is chunked in whole rows (every axis but
// the first complete) and carries HDF5's Fletcher32 checksum filter: each chunk is stored with
// a 32-bit checksum of its bytes, which HDF5 verifies whenever it reads the chunk, refusing a
// chunk whose bytes changed. Scalars (HDF5 cannot chunk them) and datasets without elements
// stay contiguous and carry no checksum. Files written before chunking are contiguous
// throughout; readers see no difference (the filter is built into every HDF5 library).
//
// Chunk rows. A row of a dataset of extents [d0, d1, ...] with elements of b bytes has
// B = b * d1 * d2 * ... bytes; a chunk holds at most r_max = max(1, floor(kChunkBytes / B)) rows,
// the dataset needs c = ceil(d0 / r_max) chunks, and each holds r = ceil(d0 / c) rows, so the
// last chunk's padding (allocated, never used) stays below c rows. E.g. 100,000 rows of a
// float64 column: r_max = 511, c = 196, r = 511 (4,088 bytes); of the 256-byte message:
// r_max = 15, c = 6,667, r = 15.
//
// A chunk is the unit of I/O: writing one row rewrites (and re-checksums) its whole chunk when
// HDF5 writes it out, at a flush or when its chunk cache evicts it. Committed rows share chunks
// with the rows written after them, so a chunk write that a kill -9 cuts in two would leave
// committed rows failing their checksum. Linux copies a write() into the page cache a page at
// a time and stops between pages only, so a write within one page is never cut: every chunk
// is kept within one kPageBytes page. kChunkBytes + the 4-byte checksum = kPageBytes, and
// every object of at least kAlignedBytes starts at a page boundary (H5Pset_alignment), so
// chunks of 512 .. 4,096 bytes fill one page; smaller ones come from HDF5's small-data blocks
// of 2 KiB, themselves page-aligned (tests/faults checks that no chunk crosses a page).

#include <H5Cpp.h>

#include <cstddef>
#include <string>
#include <vector>

namespace buckle::io::h5 {

inline constexpr std::size_t kPageBytes = 4096;
inline constexpr std::size_t kChunkBytes = kPageBytes - 4;
inline constexpr std::size_t kAlignedBytes = 512;
inline constexpr unsigned kChunkIndexK = 4;

// Chunk extents [r, d1, d2, ...] of a dataset of extents `dims` (see above); empty if the
// dataset is not chunked (a scalar, or an extent of 0).
std::vector<hsize_t> chunk_extents(const std::vector<hsize_t>& dims, std::size_t element_bytes);

// Sets the layout of `plist` for a dataset of extents `dims`: chunked with the Fletcher32 filter
// where chunk_extents() gives chunks, contiguous otherwise.
void set_checksummed_layout(H5::DSetCreatPropList& plist, const std::vector<hsize_t>& dims,
                            std::size_t element_bytes);

// The index of each chunked dataset's chunks (a version 1 B-tree in this file format): nodes of
// 2 K entries, K = kChunkIndexK. A node of a one-axis dataset takes 24 + (2 K + 1) 24 + 2 K 8
// bytes: 304 for K = 4, 2,096 for HDF5's default K = 32; most datasets are one chunk, one
// node. Deeper trees in return: 100,000 rows of the message (6,667 chunks) take 5 to 7 levels
// (nodes are half to wholly full).
void set_chunk_index(H5::FileCreatPropList& creation);

// Page alignment (above) of the objects a file being created allocates.
void set_chunk_placement(H5::FileAccPropList& creation_access);

// The raw-data chunk cache of every dataset opened through `access`: a few chunks per dataset
// (enough for the rows a writer has in flight; HDF5's default, 1 MiB per open dataset, would
// let a run's memory grow with its row count).
void set_chunk_cache(H5::FileAccPropList& access);

// Whether a dataset carries the Fletcher32 filter.
bool has_checksum(const H5::DataSet& dataset);

// What is wrong with the chunk index of a checksummed dataset ("" if nothing, or if `dataset`
// carries no checksum). The layout and the index are metadata, which this file format stores
// without checksums, so a damaged chunk extent or filter mask would let data be read through
// the wrong chunk shape, or a chunk be read unchecked. The writer allocates every chunk at
// creation and filters each, so: every chunk of the dataspace is in the index, with filter mask
// 0 (its checksum applied), holding its rows' bytes plus the 4-byte checksum.
std::string chunk_index_problem(const H5::DataSet& dataset);

// The outcome of reading every element of a dataset.
struct StoredDataRead {
  bool ok = true;
  bool checksum_mismatch = false;  // a chunk failed its Fletcher32 checksum
  hsize_t first_row = 0;           // the rows of the block (chunk) that failed, [first_row, last_row]
  hsize_t last_row = 0;
  std::string detail;              // HDF5's message (the latest error stack)
};

// Reads every element of `dataset` with its stored type, a chunk at a time (contiguous: blocks
// of whole rows of at most about 1 MiB), so that every chunk passes through its checksum; stops
// at the first block that cannot be read. Never throws for a dataset that cannot be read.
StoredDataRead read_every_element(const H5::DataSet& dataset);

}  // namespace buckle::io::h5
