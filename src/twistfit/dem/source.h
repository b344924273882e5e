// twistfit/dem/source.h — where the pair's parameters come from: a fit JSON or a batch group.
//
//   ReadFitJson(path): `twistfit fit --json` output (schema twistfit.fit/1, docs/cli.md "fit"):
//     parameters.{mu,G,eta}.value and their interval (the "ciNN" key, level from "level" or the
//     key), status, warnings (the reason when the status is not ok). eta counts only when the
//     model is not "elastic" and eta is positive.
//   ReadBatchGroup(dir, group): a `twistfit batch` output directory (docs/cli.md "batch"):
//     DIR/groups.csv rows `group,quantity,n,mean,sd,ci95_lo,ci95_hi[,...,tau,...]` for mu, G, eta
//     give the group's mean, the interval of the mean and the between-fruit spread. The spread
//     (Estimate::sd, sd_kind) is `tau` when the column is there and filled: the DerSimonian-Laird
//     between-fruit standard deviation (batch/group_stats.h), the spread of the fruit population
//     with each fit's measurement error taken out, which is what a DEM assigns per particle.
//     The plain `sd` of the samples adds each fit's measurement error to it (sd^2 ~ tau^2 +
//     mean s_i^2), so particles drawn with it would scatter more than the fruit do; it is used
//     (sd_kind "sd") only when tau is absent (fewer than two samples with a standard error, or
//     a groups.csv of the minimal layout). tau = 0: the fruit do not differ beyond what the fits
//     resolve (identical particles). DIR/summary.csv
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
