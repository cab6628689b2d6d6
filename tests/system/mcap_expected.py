"""What an MCAP export of a recording must hold, from the SQLite file itself (tests/system/mcap.sh,
read by tools/js/check_mcap.mjs): per topic its type, columns and rows (stably sorted by recv_ns,
the export's order; integers as decimal strings, exact in JSON), the sample count `wmr info`
printed, and the metadata table.

  mcap_expected.py REC.db INFO.txt OUT.json
"""
import json
import sqlite3
import sys

rec, info_file, out = sys.argv[1:4]
db = sqlite3.connect(rec)
info = {}
for line in open(info_file, encoding="utf-8"):
    parts = line.split()
    if len(parts) == 6 and "/" in parts[0] and parts[3].isdigit():
        info[parts[0]] = int(parts[3])
topics = {}
for table, typ in db.execute("select table_name, type from topics order by table_name"):
    cur = db.execute('select * from "%s" order by rowid' % table.replace('"', '""'))
    cols = [c[0] for c in cur.description]
    if cols[0] != "recv_ns":
        sys.exit("%s: first column %s, expected recv_ns" % (table, cols[0]))
    rows = [[str(v) if isinstance(v, int) else v for v in r] for r in cur]
    rows.sort(key=lambda r: int(r[0]))  # stable: the recorder's order among equal times
    if table not in info:
        sys.exit("%s: not in the output of wmr info" % table)
    topics[table] = {"type": typ, "fields": cols[1:], "rows": rows, "info_samples": info[table]}
meta = dict(db.execute("select key, value from metadata"))
json.dump({"topics": topics, "metadata": meta}, open(out, "w", encoding="utf-8"))
print("%s: %d topics, %d rows" % (rec, len(topics), sum(len(t["rows"]) for t in topics.values())))
