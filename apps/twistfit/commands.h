// apps/twistfit/commands.h — what a command's file (cmd_NAME.cc) includes: the table's types and
// the Setup declarations (command_table.h, the contract), and CLI11, which each Setup uses.
#pragma once

#include <CLI/CLI.hpp>

#include "command_table.h"
