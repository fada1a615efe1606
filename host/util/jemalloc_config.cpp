// The programs allocate through jemalloc (linked in place of glibc's malloc), configured by this
// string, which jemalloc reads at its first allocation.
//
// thp:always asks for transparent huge pages on jemalloc's mappings (Debian's kernels default to
// THP on request only). A million-point cloud fills fresh buffers of tens of megabytes at every
// step; with 4 KiB pages each of them costs thousands of page faults, and under a virtualised
// MMU those dominated reading, sorting and writing clouds. Measured on the 2-core build machine,
// `phenorig filter normals` on 1.2M points: 1.85 s with glibc's malloc, 1.43 s with this.
// The kernel still decides: where THP is off, this changes nothing.
extern "C" {
// jemalloc looks this symbol up by name; it is read, never written.
extern const char* const malloc_conf;
const char* const malloc_conf = "thp:always,metadata_thp:auto";
}
