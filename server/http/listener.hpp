#pragma once
// Accepts connections and starts a session on each (chat-multi's listener), handing them to the network threads'
// io_contexts in turn: a connection lives on one thread from accept to close, and that thread alone runs its
// io_context, so a connection needs no strand. Internal.
#include <expected>
#include <memory>
#include <string>
#include <vector>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>

namespace fayin::http {

struct SharedState;

class Listener : public std::enable_shared_from_this<Listener> {
 public:
  // ioc: where the acceptor runs (also the first of threads); threads: one io_context per network thread.
  Listener(boost::asio::io_context& ioc, std::vector<boost::asio::io_context*> threads, std::shared_ptr<SharedState> state);
  // Resolves host, binds and listens; the bound port, or "--listen HOST:PORT: reason".
  std::expected<unsigned short, std::string> open(const std::string& host, unsigned short port);
  void run();
  // Stops accepting, from any thread; new connections are refused by the kernel from then on.
  void close();

 private:
  void do_accept();
  void on_accept(const boost::system::error_code& ec, boost::asio::ip::tcp::socket socket);
  void on_retry(const boost::system::error_code& ec);

  boost::asio::io_context& ioc_;
  const std::vector<boost::asio::io_context*> threads_;
  std::size_t next_thread_ = 0;  // the io_context of the next connection
  std::shared_ptr<SharedState> state_;
  boost::asio::strand<boost::asio::io_context::executor_type> strand_;
  boost::asio::ip::tcp::acceptor acceptor_;
  boost::asio::steady_timer retry_;
};

}  // namespace fayin::http
