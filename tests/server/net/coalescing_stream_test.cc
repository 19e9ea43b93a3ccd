#include "server/net/coalescing_stream.h"

#include <gtest/gtest.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>

#include <boost/asio/connect.hpp>
#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/read.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

namespace odori::net {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;

// A connected pair on loopback: `server` wrapped in the stream under test, `peer` plain.
struct Pair {
  asio::io_context io{1};
  // Keeps poll() working after the context has run out of handlers.
  asio::executor_work_guard<asio::io_context::executor_type> busy = asio::make_work_guard(io);
  tcp::socket peer{io};
  std::optional<CoalescingStream> stream;

  Pair() {
    tcp::acceptor acceptor(io, tcp::endpoint(asio::ip::address_v4::loopback(), 0));
    peer.connect(acceptor.local_endpoint());
    tcp::socket server(io);
    acceptor.accept(server);
    server.set_option(tcp::no_delay(true));  // as the server's: separate sends, separate segments
    stream.emplace(std::move(server));
  }
  tcp::socket& server_socket() { return stream->next_layer().socket(); }

  // Segments the server's side has sent so far: the kernel's count, which follows the fields
  // glibc's tcp_info declares (the kernel only ever appends to it).
  std::uint32_t SegmentsSent() {
    struct {
      tcp_info glibc;
      std::uint64_t pacing_rate, max_pacing_rate, bytes_acked, bytes_received;
      std::uint32_t segs_out, segs_in;
    } info{};
    socklen_t size = sizeof info;
    EXPECT_EQ(::getsockopt(server_socket().native_handle(), IPPROTO_TCP, TCP_INFO, &info, &size),
              0);
    EXPECT_GE(size, sizeof info) << "this kernel does not count segments";
    return info.segs_out;
  }
  void Write(const std::string& text, int* done, beast::error_code* failed = nullptr) {
    asio::async_write(*stream, asio::buffer(text), [done, failed](beast::error_code ec, std::size_t) {
      if (ec && failed) *failed = ec;
      ++*done;
    });
  }
  std::string Read(std::size_t n) {
    std::string got(n, '\0');
    asio::read(peer, asio::buffer(got));
    return got;
  }
};

TEST(CoalescingStreamTest, HeldWritesLeaveInOneSegmentOnRelease) {
  Pair p;
  const std::string one = "first frame ", two = "second frame ", three = "third";
  int done = 0;
  p.stream->Hold();
  p.Write(one, &done);
  p.Write(two, &done);
  p.Write(three, &done);
  p.io.poll();
  EXPECT_EQ(done, 3) << "a held write is reported done once it is gathered";
  EXPECT_EQ(p.peer.available(), 0u) << "nothing is sent while held";
  const std::uint32_t before = p.SegmentsSent();
  p.stream->Release();
  p.io.poll();
  EXPECT_EQ(p.Read(one.size() + two.size() + three.size()), one + two + three);
  EXPECT_EQ(p.SegmentsSent() - before, 1u);
}

TEST(CoalescingStreamTest, AnUnheldWriteGoesOutAtOnce) {
  Pair p;
  const std::string text = "pong";
  int done = 0;
  const std::uint32_t before = p.SegmentsSent();
  p.Write(text, &done);
  p.io.poll();
  EXPECT_EQ(done, 1);
  EXPECT_EQ(p.Read(text.size()), text);
  EXPECT_EQ(p.SegmentsSent() - before, 1u);
}

TEST(CoalescingStreamTest, WritesAreHeldBackWhileThePeerDoesNotRead) {
  Pair p;
  const int small = 64 * 1024;
  p.server_socket().set_option(asio::socket_base::send_buffer_size(small));
  p.peer.set_option(asio::socket_base::receive_buffer_size(small));
  const std::string chunk(32 * 1024, 'x');
  std::uint64_t reported = 0;
  beast::error_code failed;
  bool stop = false, stopped = false;
  // Each completed write starts the next, as Beast's writer does; the chain must stall.
  std::function<void()> next = [&] {
    asio::async_write(*p.stream, asio::buffer(chunk), [&](beast::error_code ec, std::size_t n) {
      if (ec) failed = ec;
      reported += n;
      if (stop || ec || reported >= (256u << 20))
        stopped = true;
      else
        next();
    });
  };
  next();
  for (int i = 0; i < 100000 && p.io.poll() > 0; ++i) {
  }
  ASSERT_FALSE(failed) << failed.message();
  // The kernel's buffers (it doubles what is asked, and loopback adds its own) plus what may
  // wait in the stream: far from the 256 MiB the chain would write unchecked.
  EXPECT_FALSE(stopped) << "the chain ran to its end";
  EXPECT_LT(reported, 8u << 20) << "reported " << reported << " bytes written";
  EXPECT_GT(reported, CoalescingStream::kMaxWaiting);
  // Reading lets the chain's last write complete, and everything reported arrives.
  stop = true;
  std::string got(64 * 1024, '\0');
  std::uint64_t received = 0;
  bool only_x = true;
  while (!stopped || received < reported) {
    p.io.poll();
    if (p.peer.available() > 0) {
      const std::size_t n = p.peer.read_some(asio::buffer(got));
      only_x = only_x && got.substr(0, n).find_first_not_of('x') == std::string::npos;
      received += n;
    } else {
      p.io.run_one_for(std::chrono::milliseconds(10));  // waits for the socket to drain
    }
  }
  EXPECT_EQ(received, reported);
  EXPECT_TRUE(only_x);
}

// A write held back behind a send holds, as Beast's writer does, the stream it writes to. When
// the I/O context shuts down with that send unfinished, both must go: nothing may keep the
// other alive.
TEST(CoalescingStreamTest, ShuttingDownWithWritesHeldBackLeavesNothingBehind) {
  auto io = std::make_unique<asio::io_context>(1);
  std::weak_ptr<CoalescingStream> watch;
  {
    tcp::acceptor acceptor(*io, tcp::endpoint(asio::ip::address_v4::loopback(), 0));
    tcp::socket peer(*io, tcp::v4());
    peer.set_option(asio::socket_base::receive_buffer_size(64 * 1024));
    peer.connect(acceptor.local_endpoint());
    tcp::socket server(*io);
    acceptor.accept(server);
    server.set_option(asio::socket_base::send_buffer_size(64 * 1024));
    auto stream = std::make_shared<CoalescingStream>(std::move(server));
    watch = stream;
    const auto chunk = std::make_shared<std::string>(32 * 1024, 'x');
    std::function<void(std::shared_ptr<CoalescingStream>)> next =
        [&next, chunk](std::shared_ptr<CoalescingStream> s) {
          CoalescingStream& target = *s;
          asio::async_write(target, asio::buffer(*chunk),
                            [&next, s = std::move(s)](beast::error_code ec, std::size_t) {
                              if (!ec) next(s);
                            });
        };
    next(std::move(stream));
    for (int i = 0; i < 100000 && io->poll() > 0; ++i) {
    }
    ASSERT_FALSE(watch.expired()) << "a write is held back, holding the stream";
    peer.close();
  }
  io.reset();  // destroys what never ran
  EXPECT_TRUE(watch.expired()) << "the stream outlived its I/O context";
}

TEST(CoalescingStreamTest, AFailedSendFailsLaterWritesAndClosesTheSocket) {
  Pair p;
  p.peer.set_option(asio::socket_base::linger(true, 0));  // close with a reset
  p.peer.close();
  int done = 0;
  beast::error_code failed;
  for (int i = 0; i < 1000 && !failed; ++i) {
    p.Write("after the reset", &done, &failed);
    p.io.poll();
  }
  EXPECT_TRUE(failed) << "a write after a failed send reports the failure";
  EXPECT_FALSE(p.server_socket().is_open());
  beast::error_code again;
  p.Write("and again", &done, &again);
  p.io.poll();
  EXPECT_TRUE(again);
}

// A WebSocket server over the stream under test and a plain Beast client, connected.
struct WebSocketPair {
  asio::io_context io{1};
  asio::executor_work_guard<asio::io_context::executor_type> busy = asio::make_work_guard(io);
  websocket::stream<CoalescingStream> server{tcp::socket(io)};
  websocket::stream<tcp::socket> client{io};

  WebSocketPair() {
    tcp::acceptor acceptor(io, tcp::endpoint(asio::ip::address_v4::loopback(), 0));
    bool accepted = false, handshaken = false;
    acceptor.async_accept([&](beast::error_code ec, tcp::socket s) {
      EXPECT_FALSE(ec);
      server.next_layer().next_layer().socket() = std::move(s);
      server.async_accept([&](beast::error_code ec2) {
        EXPECT_FALSE(ec2) << ec2.message();
        accepted = true;
      });
    });
    client.next_layer().async_connect(acceptor.local_endpoint(), [&](beast::error_code ec) {
      EXPECT_FALSE(ec);
      client.async_handshake("localhost", "/", [&](beast::error_code ec2) {
        EXPECT_FALSE(ec2) << ec2.message();
        handshaken = true;
      });
    });
    while (!(accepted && handshaken)) io.run_one();
  }
  // Sends `text` as one message whose bytes are still on their way when this returns.
  void SendHeld(const std::string& text, std::function<void()> then) {
    server.next_layer().Hold();
    server.async_write(asio::buffer(text), [this, then](beast::error_code ec, std::size_t) {
      EXPECT_FALSE(ec);
      server.next_layer().Release();
      then();
    });
  }
};

// Under Beast's WebSocket stream: a large message, then the server's close, arrive whole and
// in order.
TEST(CoalescingStreamTest, AWebSocketCloseFollowsTheLastMessage) {
  WebSocketPair p;
  auto& io = p.io;
  auto& server = p.server;
  auto& client = p.client;
  const std::string big(3 << 20, 'm');  // more than may wait, and more than a socket buffer
  p.SendHeld(big, [&] { server.async_close(websocket::close_code::normal, [](auto) {}); });
  beast::flat_buffer got;
  beast::error_code read_ec;
  bool read_done = false;
  client.async_read(got, [&](beast::error_code ec, std::size_t) {
    read_ec = ec;
    read_done = true;
  });
  while (!read_done) io.run_one();
  ASSERT_FALSE(read_ec) << read_ec.message();
  EXPECT_EQ(got.size(), big.size());
  got.clear();
  bool closed = false;
  client.async_read(got, [&](beast::error_code ec, std::size_t) {
    EXPECT_EQ(ec, websocket::error::closed);
    closed = true;
  });
  while (!closed) io.run_one();
  EXPECT_EQ(client.reason().code, websocket::close_code::normal);
}

// The client closes while a large message is still being sent: the server's answering close
// frame waits behind it, and the connection is torn down only once both have gone, so the
// client's closing handshake completes cleanly.
TEST(CoalescingStreamTest, TheAnswerToAClientsCloseWaitsForWhatIsBeingSent) {
  WebSocketPair p;
  const std::string big(3 << 20, 'm');
  beast::flat_buffer server_got;
  beast::error_code server_read = beast::error::timeout, client_close = beast::error::timeout;
  bool server_done = false, client_done = false;
  p.SendHeld(big, [&] {
    p.server.async_read(server_got, [&](beast::error_code ec, std::size_t) {
      server_read = ec;
      server_done = true;
    });
    p.client.async_close(websocket::close_code::going_away, [&](beast::error_code ec) {
      client_close = ec;
      client_done = true;
    });
  });
  while (!(server_done && client_done)) p.io.run_one();
  EXPECT_EQ(server_read, websocket::error::closed);
  EXPECT_FALSE(client_close) << client_close.message();
}

}  // namespace
}  // namespace odori::net
