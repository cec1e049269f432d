#include "cmpcc/io/rosbag_writer.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "cmpcc/io/ros_message_encoding.hpp"

namespace cmpcc::io {
namespace {

constexpr char kVersionLine[] = "#ROSBAG V2.0\n";
// Op codes of the record types (the op field of every record header).
constexpr std::uint8_t kOpMessageData = 0x02;
constexpr std::uint8_t kOpFileHeader = 0x03;
constexpr std::uint8_t kOpIndexData = 0x04;
constexpr std::uint8_t kOpChunk = 0x05;
constexpr std::uint8_t kOpChunkInfo = 0x06;
constexpr std::uint8_t kOpConnection = 0x07;
// The file header record's header and data together are this long (the data is spaces), so that
// it can be rewritten in place once the index position is known.
constexpr std::size_t kFileHeaderLength = 4096;
constexpr std::uint32_t kIndexVersion = 1;
constexpr std::uint32_t kChunkInfoVersion = 1;

std::string packUint32(std::uint32_t value) {
  RosMessageEncoder encoder;
  encoder.uint32(value);
  return encoder.take();
}

std::string packUint64(std::uint64_t value) {
  RosMessageEncoder encoder;
  encoder.uint64(value);
  return encoder.take();
}

std::string packTime(RosTime value) {
  RosMessageEncoder encoder;
  encoder.time(value);
  return encoder.take();
}

std::uint32_t length32(std::size_t length, const char* what) {
  if (length > std::numeric_limits<std::uint32_t>::max()) {
    throw std::runtime_error(std::string("ROS bag: ") + what + " of " + std::to_string(length) +
                             " bytes is too long for the format");
  }
  return static_cast<std::uint32_t>(length);
}

// One name=value field of a record header (or of a connection header): its length, then the
// name, '=' and the value's bytes.
void appendField(std::string& header, const std::string& name, const std::string& value) {
  header += packUint32(length32(name.size() + 1 + value.size(), "a header field"));
  header += name;
  header += '=';
  header += value;
}

std::string opField(std::uint8_t op) {
  std::string header;
  appendField(header, "op", std::string(1, static_cast<char>(op)));
  return header;
}

// <header_len><header><data_len><data>
std::string record(const std::string& header, const std::string& data) {
  std::string bytes = packUint32(length32(header.size(), "a record header"));
  bytes += header;
  bytes += packUint32(length32(data.size(), "a record's data"));
  bytes += data;
  return bytes;
}

}  // namespace

RosbagWriter::RosbagWriter(std::ostream& out, std::size_t chunk_threshold)
    : out_(out), chunk_threshold_(chunk_threshold) {
  const std::streampos start = out_.tellp();
  if (start < 0) throw std::runtime_error("ROS bag: the output stream cannot seek");
  start_ = static_cast<std::uint64_t>(start);
  writeBytes(kVersionLine);
  writeBytes(fileHeaderRecord(0));
}

std::uint32_t RosbagWriter::addConnection(const std::string& topic, const RosMessageType& type,
                                          bool latching) {
  if (closed_) throw std::invalid_argument("ROS bag: addConnection after close");
  if (topic.empty()) throw std::invalid_argument("ROS bag: a connection needs a topic");
  Connection connection;
  connection.topic = topic;
  appendField(connection.header, "topic", topic);
  appendField(connection.header, "type", type.name);
  appendField(connection.header, "md5sum", type.md5);
  appendField(connection.header, "message_definition", type.definition);
  if (latching) appendField(connection.header, "latching", "1");
  connections_.push_back(std::move(connection));
  return static_cast<std::uint32_t>(connections_.size() - 1);
}

void RosbagWriter::write(std::uint32_t connection, RosTime stamp, const std::string& message) {
  if (closed_) throw std::invalid_argument("ROS bag: write after close");
  if (connection >= connections_.size()) {
    throw std::invalid_argument("ROS bag: no connection " + std::to_string(connection));
  }
  Connection& target = connections_[connection];
  if (!target.written) {
    // Numbered by its first message, as rosbag numbers connections.
    target.id = static_cast<std::uint32_t>(written_.size());
    target.written = true;
    written_.push_back(connection);
    chunk_ += connectionRecord(connection);
  }
  const std::uint32_t id = target.id;
  if (chunk_index_.empty()) {
    chunk_info_.start_time = stamp;
    chunk_info_.end_time = stamp;
  } else {
    if (stamp < chunk_info_.start_time) chunk_info_.start_time = stamp;
    if (chunk_info_.end_time < stamp) chunk_info_.end_time = stamp;
  }
  std::size_t slot = 0;
  while (slot < chunk_info_.counts.size() && chunk_info_.counts[slot].first != id) ++slot;
  if (slot == chunk_info_.counts.size()) {
    chunk_info_.counts.emplace_back(id, 0);
    chunk_index_.emplace_back();
  }
  ++chunk_info_.counts[slot].second;
  // After the entries of the same time or earlier (rosbag's bisect.insort_right).
  std::vector<IndexEntry>& entries = chunk_index_[slot];
  const IndexEntry entry{stamp, length32(chunk_.size(), "a chunk")};
  entries.insert(
      std::upper_bound(entries.begin(), entries.end(), entry,
                       [](const IndexEntry& a, const IndexEntry& b) { return a.time < b.time; }),
      entry);

  std::string header = opField(kOpMessageData);
  appendField(header, "conn", packUint32(id));
  appendField(header, "time", packTime(stamp));
  chunk_ += record(header, message);
  if (chunk_.size() > chunk_threshold_) flushChunk();
}

void RosbagWriter::flushChunk() {
  if (chunk_index_.empty() && chunk_.empty()) return;
  chunk_info_.position = position_;
  std::string header = opField(kOpChunk);
  appendField(header, "compression", "none");
  appendField(header, "size", packUint32(length32(chunk_.size(), "a chunk")));
  writeBytes(record(header, chunk_));
  for (std::size_t slot = 0; slot < chunk_index_.size(); ++slot) {
    const std::uint32_t connection = chunk_info_.counts[slot].first;
    const std::vector<IndexEntry>& entries = chunk_index_[slot];
    std::string index_header = opField(kOpIndexData);
    appendField(index_header, "conn", packUint32(connection));
    appendField(index_header, "ver", packUint32(kIndexVersion));
    appendField(index_header, "count", packUint32(length32(entries.size(), "an index")));
    std::string data;
    for (const IndexEntry& entry : entries) {
      data += packTime(entry.time);
      data += packUint32(entry.offset);
    }
    writeBytes(record(index_header, data));
  }
  chunks_.push_back(chunk_info_);
  chunk_.clear();
  chunk_index_.clear();
  chunk_info_ = ChunkInfo{};
}

void RosbagWriter::close() {
  if (closed_) return;
  flushChunk();
  const std::uint64_t index_position = position_;
  // Only the connections that got a message (a reader expects an index for each one).
  for (const std::uint32_t connection : written_) writeBytes(connectionRecord(connection));
  for (const ChunkInfo& chunk : chunks_) {
    std::string header = opField(kOpChunkInfo);
    appendField(header, "ver", packUint32(kChunkInfoVersion));
    appendField(header, "chunk_pos", packUint64(chunk.position));
    appendField(header, "start_time", packTime(chunk.start_time));
    appendField(header, "end_time", packTime(chunk.end_time));
    appendField(header, "count", packUint32(length32(chunk.counts.size(), "a chunk's count")));
    std::string data;
    for (const auto& [connection, count] : chunk.counts) {
      data += packUint32(connection);
      data += packUint32(count);
    }
    writeBytes(record(header, data));
  }
  const std::uint64_t end = position_;
  out_.seekp(static_cast<std::streamoff>(start_ + sizeof kVersionLine - 1));
  checkStream();
  out_ << fileHeaderRecord(index_position);
  out_.seekp(static_cast<std::streamoff>(start_ + end));
  out_.flush();
  checkStream();
  closed_ = true;
}

void RosbagWriter::writeBytes(const std::string& bytes) {
  out_.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  checkStream();
  position_ += bytes.size();
}

std::string RosbagWriter::connectionRecord(std::uint32_t connection) const {
  const Connection& target = connections_[connection];
  std::string header = opField(kOpConnection);
  appendField(header, "topic", target.topic);
  appendField(header, "conn", packUint32(target.id));
  return record(header, target.header);
}

std::string RosbagWriter::fileHeaderRecord(std::uint64_t index_position) const {
  std::string header = opField(kOpFileHeader);
  appendField(header, "index_pos", packUint64(index_position));
  appendField(header, "conn_count", packUint32(static_cast<std::uint32_t>(written_.size())));
  appendField(header, "chunk_count", packUint32(static_cast<std::uint32_t>(chunks_.size())));
  // Fixed-size fields only: the record has the same length before and after the flight.
  return record(header, std::string(kFileHeaderLength - header.size(), ' '));
}

void RosbagWriter::checkStream() const {
  if (!out_) throw std::runtime_error("ROS bag: write failed");
}

}  // namespace cmpcc::io
