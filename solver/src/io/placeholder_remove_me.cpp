// TEMPORARY: the I/O helper replaces this file with hlsp_json.cpp.
namespace hqp { int hlsp_io_placeholder = 0; }
