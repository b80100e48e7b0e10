# Expected diagnostics of every file in this folder: CODE LINE:COL, in source order.
# Each file exercises one family of checks; tests/lang/test_lang_bad_corpus.py compares
# the compiler's findings with these lists exactly (no more, no fewer).

binary.sg:
  - E002 1:1
calls.sg:
  - E601 13:14
  - E602 14:14
  - E603 15:46
  - E604 16:27
  - E606 17:35
  - E602 18:14
  - E607 18:27
  - E604 18:39
  - E605 24:14
  - E605 30:14
  - E605 36:14
empty.sg:
  - W001 1:1
inconsistent.sg:
  - E310 3:12
missing_brace.sg:
  - E003 7:56
  - E108 12:10
names.sg:
  - E113 2:5
  - E101 3:5
  - E105 5:22
  - E106 5:40
  - E107 8:13
  - E108 11:10
  - E108 12:5
  - E104 15:10
not_utf8.sg:
  - E004 3:14
objects.sg:
  - E109 7:9
  - E110 8:13
  - E112 9:13
  - E112 10:13
  - E111 11:33
  - E110 12:58
  - E110 13:12
  - E114 14:18
  - E114 15:17
  - E114 16:9
  - E111 17:17
regions.sg:
  - E501 7:18
  - E502 8:18
  - E504 9:42
  - E503 10:47
  - E504 11:40
  - E402 12:31
  - E504 13:34
  - E505 14:18
  - E506 15:27
  - E402 16:54
  - E505 17:24
  - E505 18:27
  - E507 19:39
  - E506 20:58
  - E506 21:69
  - E402 21:92
  - E504 22:43
  - E402 23:42
  - E505 24:24
  - E504 26:18
  - E504 27:18
structure.sg:
  - E201 3:10
  - E203 3:10
  - E202 9:11
  - E204 11:12
  - E205 18:13
  - E205 18:21
  - E206 29:5
  - E207 42:5
  - E208 42:26
  - E209 47:12
syntax_recovery.sg:
  - E001 9:17
  - E001 11:35
  - E002 13:23
  - E001 15:5
  - E001 15:26
  - E108 21:10
syntax_errors.sg:
  - E002 6:22
  - E001 12:17
time.sg:
  - E301 3:17
  - E303 4:16
  - E302 4:33
  - E301 5:12
  - W301 6:12
  - E402 7:15
  - E403 7:27
  - E401 7:40
  - E404 14:18
  - E208 15:26
  - E114 16:26
truncated.sg:
  - E003 4:19
uses.sg:
  - E102 2:13
  - E103 3:16
  - E103 4:17
clearance.sg:
  - E508 8:18
  - E508 9:16
  - E509 10:38
  - E402 11:33
  - E504 12:16
  - E508 13:9
  - E508 14:16
  - E114 15:9
  - E110 17:67
  - E207 20:5
  - E508 20:24
