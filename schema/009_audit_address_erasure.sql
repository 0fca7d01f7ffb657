-- An erased child's device addresses leave the audit log (docs/records.md, "Erasure"): the one change a row may
-- undergo is its address blanked. Every other column stays as appended; deletes and replaces stay refused.
DROP TRIGGER audit_log_no_update;
CREATE TRIGGER audit_log_no_update BEFORE UPDATE ON audit_log
WHEN NOT (NEW.address = '' AND NEW.id = OLD.id AND NEW.at_s = OLD.at_s AND NEW.actor_user_id = OLD.actor_user_id
          AND NEW.action = OLD.action AND NEW.object_kind = OLD.object_kind AND NEW.object_id = OLD.object_id)
BEGIN
  SELECT RAISE(ABORT, 'audit_log is append-only: rows cannot be changed, but for blanking an address');
END;
