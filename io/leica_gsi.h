// Reader of Leica GSI-8 and GSI-16 files (docs/formats.md).
//
// A line is one block of words. GSI-16 lines start with '*', their words
// have 16 data characters, GSI-8 words 8. A word: word index (WI) in
// positions 1-2 (three digits, 560-569, for the time words), information
// in 3-6 with the unit code in position 6, the sign in 7, the data from 8,
// then a blank. A line starting with '#' is a comment (azt's own
// extension: a GSI file can carry notes); a UTF-8 byte order mark is
// ignored. Unit codes (Leica TPS manuals, "Units of measurement"):
//   angles:    2 = gon, 5 decimals; 3 = decimal degrees, 5 decimals;
//              4 = degrees-minutes-seconds ddd.mmsss (seconds to 0.1");
//              5 = mil (6400 per circle), 4 decimals
//   distances: 0 = m, 3 decimals; 6 = m, 4 decimals; 8 = m, 5 decimals
// Words read: 11 point id, 21 Hz, 22 V, 31 slope distance (checked, not
// kept), 560 time hhmmss (seconds of the day). Other words are skipped
// (GSI blocks carry many: codes, ppm, heights); a block without WI 21 is not
// a reading. A reading with V > 200 gon is face II and reduced to face I
// (Hz - 200 gon, 400 gon - V).
//
// A GSI file holds the readings of one station, named by the caller (the
// campaign's {file: top.gsi, station: TOP}). Readings are tied to static
// periods by their WI 560 time (time_s; the pipeline adds the set's
// tps_time_offset_s) or, when `periods` is given, by it (the 1-based period
// of each reading in file order, stored in TpsReading::period). Without a
// WI 560 word the reading's time_s is NaN. WI 560 is a time of day: a
// reading more than 12 h earlier than the one before it is on the next day
// (86400 s added), so that a set across midnight keeps increasing times.
#ifndef AZT_IO_LEICA_GSI_H_
#define AZT_IO_LEICA_GSI_H_

#include <set>
#include <string>
#include <vector>

#include "io/tps_reading.h"

namespace azt {

struct GsiReadOptions {
  std::string station;       // name of the occupation the file belongs to
  std::vector<int> periods;  // empty, or one 1-based period per reading
  // 1-based lines the campaign excludes (file:line): not parsed; each must
  // hold a block (not blank, not a comment).
  std::set<int> skip_lines;
};

// Throws InputError (file, line, column of the word) for malformed words,
// unknown unit codes, angles out of range, or a periods list whose length
// differs from the number of readings.
std::vector<TpsReading> ReadLeicaGsi(const std::string& path,
                                     const GsiReadOptions& options);

}  // namespace azt

#endif  // AZT_IO_LEICA_GSI_H_
