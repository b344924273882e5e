// twistfit/dem/source.h — where the pair's parameters come from: a fit JSON or a batch group.
//
//   ReadFitJson(path): `twistfit fit --json` output (schema twistfit.fit/1, ../shared/docs/cli.md "fit"):
//     parameters.{mu,G,eta}.value and their interval (the "ciNN" key, level from "level" or the
//     key), status, warnings (the reason when the status is not ok). eta counts only when the
//     model is not "elastic" and eta is positive.
//   ReadBatchGroup(dir, group): a `twistfit batch` output directory (../shared/docs/cli.md "batch"):
//     DIR/groups.csv rows `group,quantity,n,mean,sd,ci95_lo,ci95_hi` for mu, G, eta give the
//     group's mean, the interval of the mean and the between-fruit sd; DIR/summary.csv
//     (`sample,group,file,status,message,...`) says how many of the group's samples are not ok
//     (then the status is "samples_not_ok" with their names and messages).
// Throws InputError (file, line, column, what was expected) for unreadable or malformed input
// and UsageError for an unknown group (listing the groups there are).
#pragma once

#include <string>

#include "twistfit/dem/material.h"

namespace twistfit::dem {

PairFit ReadFitJson(const std::string& path);
PairFit ReadBatchGroup(const std::string& dir, const std::string& group);

}  // namespace twistfit::dem
