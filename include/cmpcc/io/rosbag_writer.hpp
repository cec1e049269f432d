#pragma once
/// @file
/// A ROS 1 bag (format 2.0, http://wiki.ros.org/Bags/Format/2.0) written from serialized
/// messages, without ROS: the version line, the file header record padded to 4096 bytes, then
/// chunks (uncompressed), each holding the connection records of the connections first seen in
/// it and the message data records, and followed by one index data record per connection it
/// holds; at the end (the file header's index_pos) every connection record again and one chunk
/// info record per chunk. Records, their fields and their order as rosbag's own Python writer
/// (bag.py, uncompressed) lays them out, connections numbered 0, 1, ... in the order of their
/// first message: the same messages written in the same order give the same bytes (checked by
/// tests/cli/check_flight_bag.py).

#include <cstddef>
#include <cstdint>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "cmpcc/io/ros_message_types.hpp"
#include "cmpcc/io/ros_time.hpp"

namespace cmpcc::io {

class RosbagWriter {
 public:
  /// A chunk is closed once it holds more than this many bytes (rosbag's default, 768 KiB).
  static constexpr std::size_t kDefaultChunkThreshold = 768 * 1024;

  /// Writes the version line and a placeholder file header at the current position of `out`,
  /// which must be binary and seekable (an ofstream, an ostringstream) and outlive the writer.
  explicit RosbagWriter(std::ostream& out, std::size_t chunk_threshold = kDefaultChunkThreshold);
  RosbagWriter(const RosbagWriter&) = delete;
  RosbagWriter& operator=(const RosbagWriter&) = delete;

  /// A connection (one per topic here) of messages of `type`; `latching`: a late subscriber
  /// gets the last message (rosbag play re-publishes it latched). Returns its handle for write()
  /// (0, 1, ... in the order added; the bag's own connection ids follow the first messages).
  /// Throws std::invalid_argument on an empty topic or after close().
  std::uint32_t addConnection(const std::string& topic, const RosMessageType& type,
                              bool latching = false);
  /// One serialized message of `connection`, received at `stamp` (any order: the index is kept
  /// sorted by time, as readers expect). Throws std::invalid_argument
  /// on an unknown connection or after close(), std::runtime_error when the stream fails.
  void write(std::uint32_t connection, RosTime stamp, const std::string& message);
  /// Writes the last chunk, the index section and the final file header; a connection that got
  /// no message is left out (rosbag's reader expects an index for every connection). Throws
  /// std::runtime_error when the stream fails. A bag that is not closed has index_pos 0, which
  /// readers treat as unindexed.
  void close();

 private:
  struct Connection {
    std::string topic;
    std::string header;    ///< the connection header: topic, type, md5sum, message_definition...
    bool written = false;  ///< its record is in a chunk already
    std::uint32_t id = 0;  ///< in the bag, once written
  };
  struct IndexEntry {
    RosTime time;
    std::uint32_t offset = 0;  ///< of the message data record in the chunk's data
  };
  struct ChunkInfo {
    std::uint64_t position = 0;  ///< of the chunk record in the file
    RosTime start_time;
    RosTime end_time;
    /// Messages per connection, in the order the connections first appear in the chunk.
    std::vector<std::pair<std::uint32_t, std::uint32_t>> counts;
  };

  void writeBytes(const std::string& bytes);
  void flushChunk();
  std::string connectionRecord(std::uint32_t connection) const;
  std::string fileHeaderRecord(std::uint64_t index_position) const;
  void checkStream() const;

  std::ostream& out_;
  std::uint64_t start_ = 0;     ///< where the bag starts in `out_`
  std::uint64_t position_ = 0;  ///< bytes written since start_
  std::size_t chunk_threshold_;
  std::vector<Connection> connections_;
  std::vector<std::uint32_t> written_;  ///< handles of the connections with messages, by id
  std::string chunk_;                   ///< data of the open chunk
  ChunkInfo chunk_info_;
  /// Per connection of the open chunk (in the order of counts): its entries, sorted by time.
  std::vector<std::vector<IndexEntry>> chunk_index_;
  std::vector<ChunkInfo> chunks_;
  bool closed_ = false;
};

}  // namespace cmpcc::io
