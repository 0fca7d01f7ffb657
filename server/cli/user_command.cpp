// fayin user: staff accounts from the command line (docs/accounts.md). `add` creates an admin, teacher or
// rater; `list` shows every user; `first-admin` creates the first admin once (the README's run command calls
// it before `serve` and so prints the one-time password only at the first start).
#include <CLI/CLI.hpp>

#include <chrono>
#include <iostream>
#include <memory>
#include <string>

#include "auth/accounts.hpp"
#include "auth/audit.hpp"
#include "auth/password.hpp"
#include "cli/command.hpp"
#include "cli/subcommand.hpp"
#include "store/default_speaker.hpp"

namespace fayin::cli {
namespace {

struct UserArgs {
  std::string db = kDefaultDbPath;
  std::string role;
  std::string name;
  bool password_stdin = false;
};

std::int64_t now_s() {
  return std::chrono::duration_cast<std::chrono::seconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

CommandError command_error(const auth::AuthError& e) {
  return CommandError{e.kind == auth::AuthError::Kind::failure ? kExitFailure : kExitBadInput, e.message};
}

std::expected<store::Database, CommandError> open(const std::string& path) {
  auto db = store::open_store(path);
  if (!db) return std::unexpected(CommandError{kExitFailure, db.error().message});
  return std::move(*db);
}

// Every account created from the command line is audited as the system's (actor 0) creation of a user.
CommandResult audit_creation(store::Database& db, std::int64_t user_id, std::int64_t at_s) {
  auth::AuditLog log(db);
  if (auto ok = log.append({0, "create", "user", user_id, ""}, at_s); !ok) return std::unexpected(command_error(ok.error()));
  return {};
}

CommandResult run_add(const UserArgs& a, std::ostream& out, std::ostream&) {
  const auto role = auth::parse_role(a.role);
  if (!role || *role == auth::Role::child)
    return std::unexpected(CommandError{kExitBadInput, "--role: '" + a.role + "' is not admin, teacher or rater"});
  if (auto ok = auth::check_user_name(a.name); !ok) return std::unexpected(command_error(ok.error()));
  std::string password;
  if (a.password_stdin) {
    if (!std::getline(std::cin, password))
      return std::unexpected(CommandError{kExitBadInput, "--password-stdin: no line on standard input"});
    if (!password.empty() && password.back() == '\r') password.pop_back();
    if (auto ok = auth::check_password(password); !ok) return std::unexpected(command_error(ok.error()));
  }
  auto db = open(a.db);
  if (!db) return std::unexpected(db.error());
  auth::Accounts accounts(*db);
  const std::int64_t now = now_s();
  if (a.password_stdin) {
    auto user = accounts.add_user(a.name, *role, password, now);
    if (!user) return std::unexpected(command_error(user.error()));
    if (auto ok = audit_creation(*db, user->id, now); !ok) return ok;
    out << "user " << user->name << " (" << auth::to_string(user->role) << ") created\n";
    return {};
  }
  auto created = accounts.add_user_with_one_time_password(a.name, *role, now);
  if (!created) return std::unexpected(command_error(created.error()));
  if (auto ok = audit_creation(*db, created->first.id, now); !ok) return ok;
  out << "user " << created->first.name << " (" << auth::to_string(created->first.role)
      << ") created; one-time password: " << created->second << '\n';
  return {};
}

CommandResult run_list(const UserArgs& a, std::ostream& out, std::ostream&) {
  auto db = open(a.db);
  if (!db) return std::unexpected(db.error());
  auth::Accounts accounts(*db);
  auto users = accounts.list_users();
  if (!users) return std::unexpected(command_error(users.error()));
  out << "id\tname\trole\tdisabled\n";
  for (const auth::User& u : *users)
    out << u.id << '\t' << u.name << '\t' << auth::to_string(u.role) << '\t' << (u.disabled ? "yes" : "no") << '\n';
  return {};
}

CommandResult run_first_admin(const UserArgs& a, std::ostream& out, std::ostream&) {
  auto db = open(a.db);
  if (!db) return std::unexpected(db.error());
  auth::Accounts accounts(*db);
  const std::int64_t now = now_s();
  auto created = accounts.create_first_admin(now);
  if (!created) return std::unexpected(command_error(created.error()));
  if (!*created) return {};
  if (auto ok = audit_creation(*db, (*created)->first.id, now); !ok) return ok;
  out << "first admin: " << (*created)->first.name << "; one-time password: " << (*created)->second
      << " (shown once; change it after signing in)\n";
  return {};
}

}  // namespace

void add_user_command(CLI::App& app, Action& action) {
  CLI::App* user = app.add_subcommand("user", "Staff accounts: add, list, create the first admin");
  user->require_subcommand(1);
  user->footer(
      "fayin user add --role admin|teacher|rater NAME [--db PATH] [--password-stdin]\n"
      "  NAME: 1-64 characters a-z 0-9 . _ -; without --password-stdin a one-time password is printed\n"
      "fayin user list [--db PATH]\n"
      "fayin user first-admin [--db PATH]: creates 'admin' when no admin exists and prints its one-time password");

  auto [add, add_args] =
      add_subcommand<UserArgs>(*user, action, "add", "Create an admin, teacher or rater (children get codes from a teacher)", run_add);
  add->add_option("--role", add_args->role, "admin, teacher or rater")->required();
  add->add_option("name", add_args->name, "User name: 1-64 characters a-z 0-9 . _ -")->required();
  add_db_option(add, add_args->db);
  add->add_flag("--password-stdin", add_args->password_stdin,
                "Read the password (at least " + std::to_string(auth::kMinPasswordLength) +
                    " characters) as one line from standard input instead of printing a one-time password");

  auto [list, list_args] =
      add_subcommand<UserArgs>(*user, action, "list", "Print every user: id, name, role, disabled (tab-separated)", run_list);
  add_db_option(list, list_args->db);

  auto [first, first_args] = add_subcommand<UserArgs>(
      *user, action, "first-admin", "Create the user 'admin' with a one-time password when no admin exists (else print nothing)",
      run_first_admin);
  add_db_option(first, first_args->db);
}

}  // namespace fayin::cli
