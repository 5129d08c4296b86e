// The per-sample records of a study, read in index order as often as a reduction needs: a vector in
// memory, or (the ftquad commands) the checkpoint file on disk, so that a reduction never holds every
// record — it keeps at most a few doubles per sample and the few records it reports.
#pragma once

#include <functional>
#include <vector>

namespace ftq {

template <class Record>
class RecordStore {
 public:
  virtual ~RecordStore() = default;
  virtual long long size() const = 0;
  virtual Record At(long long index) const = 0;
  /// f(index, record) for every sample, in index order.
  virtual void ForEach(const std::function<void(long long, const Record&)>& f) const = 0;
};

/// A RecordStore over records held in memory (records[i] is sample i).
template <class Record>
class VectorRecords : public RecordStore<Record> {
 public:
  explicit VectorRecords(const std::vector<Record>& records) : records_(records) {}
  long long size() const override { return static_cast<long long>(records_.size()); }
  Record At(long long index) const override { return records_[static_cast<size_t>(index)]; }
  void ForEach(const std::function<void(long long, const Record&)>& f) const override {
    for (size_t i = 0; i < records_.size(); ++i) f(static_cast<long long>(i), records_[i]);
  }

 private:
  const std::vector<Record>& records_;
};

}  // namespace ftq
