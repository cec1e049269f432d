// The bag's layout (ROS bag format 2.0) read back record by record; tests/cli/fly_bag.cpp reads a
// flight's bag with ROS's own reader.

#include "cmpcc/io/rosbag_writer.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "cmpcc/io/ros_message_encoding.hpp"
#include "cmpcc/io/ros_message_types.hpp"

namespace cmpcc::io {
namespace {

std::uint64_t readLittleEndian(const std::string& bytes, std::size_t at, int size) {
  std::uint64_t value = 0;
  for (int i = size - 1; i >= 0; --i) {
    value = (value << 8) | static_cast<unsigned char>(bytes.at(at + static_cast<std::size_t>(i)));
  }
  return value;
}

struct Record {
  std::size_t position = 0;
  std::map<std::string, std::string> fields;
  std::string data;
  int op() const { return static_cast<unsigned char>(fields.at("op").at(0)); }
  std::uint64_t field(const std::string& name) const {
    const std::string& value = fields.at(name);
    return readLittleEndian(value, 0, static_cast<int>(value.size()));
  }
};

std::map<std::string, std::string> parseFields(const std::string& header) {
  std::map<std::string, std::string> fields;
  std::size_t at = 0;
  while (at < header.size()) {
    const auto length = static_cast<std::size_t>(readLittleEndian(header, at, 4));
    const std::string field = header.substr(at + 4, length);
    const std::size_t equals = field.find('=');
    fields[field.substr(0, equals)] = field.substr(equals + 1);
    at += 4 + length;
  }
  return fields;
}

// The records from `at` to the end of `bytes`.
std::vector<Record> parseRecords(const std::string& bytes, std::size_t at, std::size_t base = 0) {
  std::vector<Record> records;
  while (at < bytes.size()) {
    Record record;
    record.position = base + at;
    const auto header_length = static_cast<std::size_t>(readLittleEndian(bytes, at, 4));
    record.fields = parseFields(bytes.substr(at + 4, header_length));
    at += 4 + header_length;
    const auto data_length = static_cast<std::size_t>(readLittleEndian(bytes, at, 4));
    record.data = bytes.substr(at + 4, data_length);
    at += 4 + data_length;
    records.push_back(std::move(record));
  }
  return records;
}

std::string smallBag(std::size_t chunk_threshold) {
  std::ostringstream out;
  RosbagWriter bag(out, chunk_threshold);
  const std::uint32_t odom = bag.addConnection("/odom", odometryType());
  const std::uint32_t corridor = bag.addConnection("/corridor", markerArrayType(), true);
  bag.write(corridor, RosTime{1, 0}, "corridor");
  for (std::uint32_t i = 0; i < 5; ++i)
    bag.write(odom, RosTime{1, 10000000 * i}, "odom" + std::to_string(i));
  bag.close();
  return out.str();
}

TEST(RosbagWriter, FileHeaderIsPaddedTo4096BytesAndPointsAtTheIndex) {
  const std::string bytes = smallBag(RosbagWriter::kDefaultChunkThreshold);
  ASSERT_EQ(bytes.substr(0, 13), "#ROSBAG V2.0\n");
  const std::vector<Record> records = parseRecords(bytes, 13);
  ASSERT_FALSE(records.empty());
  const Record& header = records.front();
  EXPECT_EQ(header.op(), 0x03);
  // Header and padding together are 4096 bytes (as rosbag's writer pads them).
  const auto header_length = readLittleEndian(bytes, 13, 4);
  EXPECT_EQ(header_length + header.data.size(), 4096U);
  EXPECT_EQ(header.data, std::string(header.data.size(), ' '));
  EXPECT_EQ(header.field("conn_count"), 2U);
  EXPECT_EQ(header.field("chunk_count"), 1U);
  // One chunk and its two index records, then the index section: the connections, the chunk info.
  std::vector<int> ops;
  for (const Record& record : records) ops.push_back(record.op());
  EXPECT_EQ(ops, (std::vector<int>{0x03, 0x05, 0x04, 0x04, 0x07, 0x07, 0x06}));
  EXPECT_EQ(header.field("index_pos"), records[4].position);
  EXPECT_EQ(records[1].position, 13U + 4104U);
}

TEST(RosbagWriter, ChunkHoldsConnectionsFirstSeenThereAndTheIndexPointsAtEachMessage) {
  const std::string bytes = smallBag(RosbagWriter::kDefaultChunkThreshold);
  const std::vector<Record> records = parseRecords(bytes, 13);
  const Record& chunk = records.at(1);
  EXPECT_EQ(chunk.fields.at("compression"), "none");
  EXPECT_EQ(chunk.field("size"), chunk.data.size());
  const std::vector<Record> inside = parseRecords(chunk.data, 0);
  std::vector<int> ops;
  for (const Record& record : inside) ops.push_back(record.op());
  // The corridor's connection and message, then the odometry's connection and its five.
  EXPECT_EQ(ops, (std::vector<int>{0x07, 0x02, 0x07, 0x02, 0x02, 0x02, 0x02, 0x02}));
  const std::map<std::string, std::string> connection = parseFields(inside[0].data);
  EXPECT_EQ(connection.at("topic"), "/corridor");
  EXPECT_EQ(connection.at("type"), "visualization_msgs/MarkerArray");
  EXPECT_EQ(connection.at("md5sum"), "d155b9ce5188fbaf89745847fd5882d7");
  EXPECT_EQ(connection.at("message_definition"), markerArrayType().definition);
  EXPECT_EQ(connection.at("latching"), "1");
  EXPECT_EQ(parseFields(inside[2].data).count("latching"), 0U);
  EXPECT_EQ(inside[1].data, "corridor");

  // Connections are numbered by their first message: the corridor 0, the odometry 1. One index
  // record per connection: the corridor's one entry, then the odometry's five (time, offset).
  EXPECT_EQ(parseFields(inside[0].data).at("topic"), "/corridor");
  EXPECT_EQ(inside[0].field("conn"), 0U);
  EXPECT_EQ(inside[2].field("conn"), 1U);
  EXPECT_EQ(records.at(2).field("conn"), 0U);
  EXPECT_EQ(records.at(2).field("count"), 1U);
  const Record& index = records.at(3);
  EXPECT_EQ(index.field("conn"), 1U);
  EXPECT_EQ(index.field("ver"), 1U);
  ASSERT_EQ(index.field("count"), 5U);
  ASSERT_EQ(index.data.size(), 5U * 12U);
  for (std::size_t i = 0; i < 5; ++i) {
    const std::size_t offset = readLittleEndian(index.data, 12 * i + 8, 4);
    const std::vector<Record> message = parseRecords(chunk.data.substr(offset), 0);
    EXPECT_EQ(message.front().op(), 0x02);
    EXPECT_EQ(message.front().data, "odom" + std::to_string(i));
    EXPECT_EQ(message.front().fields.at("time"), index.data.substr(12 * i, 8));
  }

  const Record& info = records.back();
  EXPECT_EQ(info.field("chunk_pos"), chunk.position);
  EXPECT_EQ(info.field("count"), 2U);
  // (connection, count) pairs, first appearance first.
  EXPECT_EQ(info.data.size(), 16U);
  EXPECT_EQ(readLittleEndian(info.data, 0, 4), 0U);
  EXPECT_EQ(readLittleEndian(info.data, 4, 4), 1U);
  EXPECT_EQ(readLittleEndian(info.data, 8, 4), 1U);
  EXPECT_EQ(readLittleEndian(info.data, 12, 4), 5U);
  RosMessageEncoder start;
  start.time(RosTime{1, 0});
  RosMessageEncoder end;
  end.time(RosTime{1, 40000000});
  EXPECT_EQ(info.fields.at("start_time"), start.bytes());
  EXPECT_EQ(info.fields.at("end_time"), end.bytes());
}

TEST(RosbagWriter, SmallChunksSplitTheMessagesAndTheSameCallsGiveTheSameBytes) {
  const std::string bytes = smallBag(1);  // every message closes its chunk
  const std::vector<Record> records = parseRecords(bytes, 13);
  EXPECT_EQ(records.front().field("chunk_count"), 6U);
  int chunks = 0;
  int infos = 0;
  for (const Record& record : records) {
    chunks += record.op() == 0x05 ? 1 : 0;
    infos += record.op() == 0x06 ? 1 : 0;
  }
  EXPECT_EQ(chunks, 6);
  EXPECT_EQ(infos, 6);
  EXPECT_EQ(smallBag(1), bytes);
  EXPECT_EQ(smallBag(RosbagWriter::kDefaultChunkThreshold),
            smallBag(RosbagWriter::kDefaultChunkThreshold));
}

TEST(RosbagWriter, TheIndexIsSortedByTimeWhenMessagesComeOutOfOrder) {
  std::ostringstream out;
  RosbagWriter bag(out);
  const std::uint32_t path = bag.addConnection("/path", pathType());
  bag.write(path, RosTime{2, 0}, "b");
  bag.write(path, RosTime{1, 0}, "a");
  bag.write(path, RosTime{2, 0}, "c");
  bag.close();
  const std::vector<Record> records = parseRecords(out.str(), 13);
  const Record& chunk = records.at(1);
  const Record& index = records.at(2);
  ASSERT_EQ(index.op(), 0x04);
  std::string order;
  for (std::size_t i = 0; i < 3; ++i) {
    const std::size_t offset = readLittleEndian(index.data, 12 * i + 8, 4);
    order += parseRecords(chunk.data.substr(offset), 0).front().data;
  }
  EXPECT_EQ(order, "abc");  // equal times keep their order
  RosMessageEncoder start;
  start.time(RosTime{1, 0});
  EXPECT_EQ(records.back().fields.at("start_time"), start.bytes());
}

TEST(RosbagWriter, RejectsUnknownConnectionsAndUseAfterClose) {
  std::ostringstream out;
  RosbagWriter bag(out);
  EXPECT_THROW(bag.write(0, RosTime{1, 0}, ""), std::invalid_argument);
  EXPECT_THROW(bag.addConnection("", pathType()), std::invalid_argument);
  bag.addConnection("/path", pathType());
  bag.close();
  EXPECT_THROW(bag.write(0, RosTime{1, 0}, ""), std::invalid_argument);
  EXPECT_THROW(bag.addConnection("/other", pathType()), std::invalid_argument);
  // An empty bag: the file header only, its connection left out (it has no index).
  const std::vector<Record> records = parseRecords(out.str(), 13);
  ASSERT_EQ(records.size(), 1U);
  EXPECT_EQ(records[0].field("chunk_count"), 0U);
  EXPECT_EQ(records[0].field("conn_count"), 0U);
}

TEST(RosMessageTypes, EveryTypeHasAnMd5AndItsDependencies) {
  for (const RosMessageType* type : rosMessageTypes()) {
    EXPECT_EQ(std::strlen(type->md5), 32U) << type->name;
    EXPECT_NE(std::string(type->definition).find("MSG: std_msgs/Header"), std::string::npos)
        << type->name;
  }
  EXPECT_STREQ(positionCommandType().md5, "4712f0609ca29a79af79a35ca3e3967a");
  EXPECT_EQ(std::string(positionCommandType().definition).find("std_msgs/Header header\n"), 0U);
}

}  // namespace
}  // namespace cmpcc::io
