-- Failed sign-ins are counted in memory and written as one entry per address, kind and 15-minute window
-- (docs/accounts.md, "Sign-in and rate limits"): count says how many attempts the entry stands for. Every other
-- entry stands for one. The update trigger is made again so that count, like every column but the address,
-- cannot change.
ALTER TABLE audit_log ADD COLUMN count INTEGER NOT NULL DEFAULT 1 CHECK (count >= 1);
DROP TRIGGER audit_log_no_update;
CREATE TRIGGER audit_log_no_update BEFORE UPDATE ON audit_log
WHEN NOT (NEW.address = '' AND NEW.id = OLD.id AND NEW.at_s = OLD.at_s AND NEW.actor_user_id = OLD.actor_user_id
          AND NEW.action = OLD.action AND NEW.object_kind = OLD.object_kind AND NEW.object_id = OLD.object_id
          AND NEW.count = OLD.count)
BEGIN
  SELECT RAISE(ABORT, 'audit_log is append-only: rows cannot be changed, but for blanking an address');
END;
