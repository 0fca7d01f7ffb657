#pragma once
// The server's executor, for layers (ws/, api/) that start their own async work on the server's threads.
// Kept out of server.hpp because it needs Asio.
#include <boost/asio/any_io_executor.hpp>
#include <boost/asio/io_context.hpp>

#include "http/server.hpp"

namespace fayin::http {

inline boost::asio::any_io_executor executor(Server& server) { return server.io_context().get_executor(); }

}  // namespace fayin::http
